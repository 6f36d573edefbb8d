#version 330 core
// Dear ImGui draw lists: vertex colour times the font/texture atlas sample.
in vec2 vUV;
in vec4 vColor;

uniform sampler2D uTexture;

out vec4 fragColor;

void main() { fragColor = vColor * texture(uTexture, vUV); }
