#version 330 core
// Voxel surface: per-cell height colour (viridis; side faces look it up per cell row in a
// table from C++), hemisphere plus key light, and thin cell-edge lines that fade out when cells get small on screen. One face
// direction per draw, so the normal is a uniform.
//
// Variants (the renderer picks one per face direction and chunk; each gives the same pixels
// as the full shader where it is used):
//   VOXEL_FLAT_COLOR - the colour comes from voxel.vert (top and bottom faces);
//   VOXEL_EDGES      - draw cell edges; left out where the renderer has proved that cells
//                      are at most 4 output pixels on screen, where the edge term is 0.
#if defined(VOXEL_EDGES)
in vec3 vPosition;
#elif !defined(VOXEL_FLAT_COLOR)
in float vHeight;
#endif
#ifdef VOXEL_FLAT_COLOR
flat in vec3 vColor;
#endif

uniform vec3 uNormal;        // the faces' outward unit normal
uniform float uLight;        // the faces' light: 0.38 + 0.22 sky + 0.5 key (see voxel.vert)
uniform samplerBuffer uRowColors; // viridis at the centre height of each cell row
uniform int uRowBase;        // the row (floor(z / uResolution)) of uRowColors' first entry
uniform int uRowCount;
uniform float uResolution;   // cell size, m
uniform float uEdgeStrength; // 0 = no cell edges
uniform float uPixelScale;   // rendered pixels per output pixel (2 when supersampling 2x2)

out vec4 fragColor;

void main() {
  vec3 n = uNormal;
#ifdef VOXEL_FLAT_COLOR
  vec3 shaded = vColor;
#else
  // The row of the cell this fragment belongs to (a half cell inwards), coloured by the
  // renderer's table: a lookup instead of the colour map's arithmetic on every fragment.
#if defined(VOXEL_EDGES)
  float z = vPosition.z - n.z * 0.5 * uResolution;
#else
  float z = vHeight - n.z * 0.5 * uResolution;
#endif
  int row = clamp(int(floor(z / uResolution)) - uRowBase, 0, uRowCount - 1);
  vec3 shaded = texelFetch(uRowColors, row).rgb * uLight;
#endif

#ifdef VOXEL_EDGES
  // Cell edges, measured in output pixels.
  vec3 g = vPosition / uResolution;
  vec3 w = max(fwidth(g) * uPixelScale, vec3(1e-6));
  vec3 f = abs(fract(g + 0.5) - 0.5);
  vec3 line = (1.0 - smoothstep(0.5 * w, 1.5 * w, f)) * (1.0 - abs(n));
  float edge = max(line.x, max(line.y, line.z));
  float cellPixels = 1.0 / max(w.x * (1.0 - abs(n.x)), max(w.y * (1.0 - abs(n.y)), w.z * (1.0 - abs(n.z))));
  edge *= smoothstep(4.0, 10.0, cellPixels) * uEdgeStrength;
  fragColor = vec4(shaded * (1.0 - edge), 1.0);
#else
  fragColor = vec4(shaded, 1.0);
#endif
}
