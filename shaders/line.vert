#version 330 core
// Path polyline vertex: world position to clip space; line.geom widens each segment.
layout(location = 0) in vec3 aPosition;

uniform mat4 uViewProj;

void main() { gl_Position = uViewProj * vec4(aPosition, 1.0); }
