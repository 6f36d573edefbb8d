#version 330 core
// Voxel surface, one face direction per draw: each quad's four corners are pulled from the
// quad buffer (x, y, z, packed size) by gl_VertexID = 4 * quad + corner, so the mesh needs no
// vertex attributes and no index buffer of its own.
uniform usamplerBuffer uQuads;
uniform mat4 uViewProj;
uniform float uResolution; // cell size, m
uniform float uOrigin;     // the cell index of world coordinate 0
uniform vec3 uPlane;       // added to a quad's cell: 1 along the face axis for positive faces
uniform vec3 uAxisU;       // the face's u and v axes (unit vectors)
uniform vec3 uAxisV;
uniform bool uSwapUV;      // walk v before u, so that every face winds counter-clockwise

out vec3 vPosition;

void main() {
  uvec4 q = texelFetch(uQuads, gl_VertexID >> 2);
  int c = gl_VertexID & 3;
  vec2 uv = vec2(c == 1 || c == 2 ? 1.0 : 0.0, c >= 2 ? 1.0 : 0.0);
  if (uSwapUV) uv = uv.yx;
  uv *= vec2(float((q.w & 15u) + 1u), float(((q.w >> 4) & 15u) + 1u));
  vec3 cell = vec3(q.xyz) + uPlane + uAxisU * uv.x + uAxisV * uv.y;
  vPosition = (cell - uOrigin) * uResolution;
  gl_Position = uViewProj * vec4(vPosition, 1.0);
}
