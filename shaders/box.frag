#version 330 core
// Robot box: flat colour with the same lighting as the map, a lighter front (+x body) face
// so the heading reads, and dark outlines along the box edges.
in vec3 vLocal;
in vec3 vLocalNormal;
in vec3 vNormal;

uniform vec4 uColor;
uniform vec3 uLightDir;
uniform vec3 uSize;        // box extents, m (outline width is in pixels regardless)
uniform float uOutlinePx;

out vec4 fragColor;

void main() {
  vec3 n = normalize(vNormal);
  float key = max(dot(n, uLightDir), 0.0);
  float sky = 0.5 + 0.5 * n.z;
  vec3 base = uColor.rgb;
  if (vLocalNormal.x > 0.5) base = mix(base, vec3(1.0), 0.45);  // front face
  vec3 color = base * (0.45 + 0.2 * sky + 0.45 * key);

  // Pixel distance to the nearest edge of the current face.
  vec3 p = vLocal * uSize;
  vec3 w = max(fwidth(p), vec3(1e-6));
  vec3 toEdge = (0.5 * uSize - abs(p)) / w;
  vec3 mask = 1.0 - abs(vLocalNormal);
  float d = min(mix(1e6, toEdge.x, mask.x), min(mix(1e6, toEdge.y, mask.y), mix(1e6, toEdge.z, mask.z)));
  float outline = 1.0 - smoothstep(uOutlinePx - 0.5, uOutlinePx + 0.5, d);
  color = mix(color, vec3(0.08), outline);

  fragColor = vec4(color, uColor.a);
}
