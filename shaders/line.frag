#version 330 core
// Thick lines: coverage of a capsule around the segment, anti-aliased over one pixel.
flat in vec2 gA;
flat in vec2 gB;

uniform vec4 uColor;
uniform float uHalfWidth;   // pixels

out vec4 fragColor;

void main() {
  vec2 p = gl_FragCoord.xy;
  vec2 ab = gB - gA;
  float t = clamp(dot(p - gA, ab) / max(dot(ab, ab), 1e-6), 0.0, 1.0);
  float d = length(p - (gA + t * ab));
  float coverage = clamp(uHalfWidth + 0.5 - d, 0.0, 1.0);
  if (coverage <= 0.0) discard;
  fragColor = vec4(uColor.rgb, uColor.a * coverage);
}
