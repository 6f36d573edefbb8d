#version 330 core
// Voxel surface, one face direction per draw: each quad's four corners are pulled from the
// quad buffer (x, y, z, packed size) by gl_VertexID = 4 * quad + corner, so the mesh needs no
// vertex attributes and no index buffer of its own.
//
// With VOXEL_FLAT_COLOR (top and bottom faces, which span a single cell in z) the shaded colour
// is computed here, once per quad: viridis (as render::viridis(), which fills voxel.frag's row
// table for the side faces) times the light of the face direction.
uniform usamplerBuffer uQuads;
uniform mat4 uViewProj;
uniform float uResolution; // cell size, m
uniform float uOrigin;     // the cell index of world coordinate 0
uniform vec3 uPlane;       // added to a quad's cell: 1 along the face axis for positive faces
uniform vec3 uAxisU;       // the face's u and v axes (unit vectors)
uniform vec3 uAxisV;
uniform bool uSwapUV;      // walk v before u, so that every face winds counter-clockwise

#ifdef VOXEL_FLAT_COLOR
uniform vec3 uNormal;
uniform vec3 uColormap[9];
uniform vec2 uHeightRange;
uniform vec3 uLightDir;
flat out vec3 vColor;

vec3 colormap(float t) {  // render::viridis()
  float x = clamp(t, 0.0, 1.0) * 8.0;
  int i = min(int(x), 7);
  return mix(uColormap[i], uColormap[i + 1], x - float(i));
}
#endif

// Only what voxel.frag's variant reads is interpolated (llvmpipe sets up every varying of every
// triangle): the position for cell edges, else the height for the per-cell colour.
#if defined(VOXEL_EDGES)
out vec3 vPosition;
#elif !defined(VOXEL_FLAT_COLOR)
out float vHeight;
#endif

void main() {
  uvec4 q = texelFetch(uQuads, gl_VertexID >> 2);
  int c = gl_VertexID & 3;
  vec2 uv = vec2(c == 1 || c == 2 ? 1.0 : 0.0, c >= 2 ? 1.0 : 0.0);
  if (uSwapUV) uv = uv.yx;
  uv *= vec2(float((q.w & 15u) + 1u), float(((q.w >> 4) & 15u) + 1u));
  vec3 cell = vec3(q.xyz) + uPlane + uAxisU * uv.x + uAxisV * uv.y;
  vec3 position = (cell - uOrigin) * uResolution;
  gl_Position = uViewProj * vec4(position, 1.0);
#if defined(VOXEL_EDGES)
  vPosition = position;
#elif !defined(VOXEL_FLAT_COLOR)
  vHeight = position.z;
#endif
#ifdef VOXEL_FLAT_COLOR
  float cellZ = (float(q.z) - uOrigin + 0.5) * uResolution;
  float span = max(uHeightRange.y - uHeightRange.x, 1e-6);
  vec3 base = colormap((cellZ - uHeightRange.x) / span);
  float key = max(dot(uNormal, uLightDir), 0.0);
  float sky = 0.5 + 0.5 * uNormal.z;
  float light = 0.38 + 0.22 * sky + 0.5 * key;
  vColor = base * light;
#endif
}
