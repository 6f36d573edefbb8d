#version 330 core
// Dear ImGui draw lists: 2D pixel positions, texture coordinates and packed colours.
layout(location = 0) in vec2 aPosition;
layout(location = 1) in vec2 aUV;
layout(location = 2) in vec4 aColor;

uniform mat4 uProjection;  // pixels (top-left origin) to clip space

out vec2 vUV;
out vec4 vColor;

void main() {
  vUV = aUV;
  vColor = aColor;
  gl_Position = uProjection * vec4(aPosition, 0.0, 1.0);
}
