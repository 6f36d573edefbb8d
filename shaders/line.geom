#version 330 core
// Thick lines: each segment becomes a screen-space rectangle, extended by the half width at
// both ends so consecutive segments join round (line.frag cuts out a capsule).
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;

uniform vec2 uViewport;     // pixels
uniform float uHalfWidth;   // pixels
uniform float uDepthBias;   // NDC units towards the camera

flat out vec2 gA;           // segment ends in window pixels
flat out vec2 gB;

void emit(vec2 px, float ndcZ) {
  gl_Position = vec4(px / uViewport * 2.0 - 1.0, clamp(ndcZ - uDepthBias, -1.0, 1.0), 1.0);
  EmitVertex();
}

void main() {
  vec4 a = gl_in[0].gl_Position;
  vec4 b = gl_in[1].gl_Position;
  // Clip against the near plane (z >= -w) so ends behind the eye do not flip.
  float da = a.z + a.w;
  float db = b.z + b.w;
  if (da < 0.0 && db < 0.0) return;
  if (da < 0.0) a = mix(a, b, da / (da - db));
  if (db < 0.0) b = mix(b, a, db / (db - da));
  a.w = max(a.w, 1e-6);
  b.w = max(b.w, 1e-6);
  vec2 sa = (a.xy / a.w * 0.5 + 0.5) * uViewport;
  vec2 sb = (b.xy / b.w * 0.5 + 0.5) * uViewport;
  vec2 d = sb - sa;
  float len = length(d);
  vec2 dir = len > 1e-4 ? d / len : vec2(1.0, 0.0);
  vec2 nrm = vec2(-dir.y, dir.x);
  float h = uHalfWidth + 1.0;
  gA = sa;
  gB = sb;
  // Depth is affine along the segment in window space: extrapolate it to the extended ends, so
  // every pass over the same segment (halo, core) produces identical depths.
  float za = a.z / a.w;
  float zb = b.z / b.w;
  float dz = len > 1e-4 ? (zb - za) * h / len : 0.0;
  emit(sa - dir * h - nrm * h, za - dz);
  emit(sa - dir * h + nrm * h, za - dz);
  emit(sb + dir * h - nrm * h, zb + dz);
  emit(sb + dir * h + nrm * h, zb + dz);
  EndPrimitive();
}
