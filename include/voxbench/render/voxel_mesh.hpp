#pragma once
// voxbench::render voxel surface meshes: the exposed faces of an OcTree's occupied voxels.
//
// Index:
//   FaceDirection     - the six axis directions a face can look in (+x, -x, +y, -y, +z, -z).
//   VoxelQuad         - one merged rectangle of cell faces in cell coordinates; 8 bytes.
//   VoxelChunk        - a spatial group of quads (32^3 cells) with its bounds, one bucket per
//                       direction, so a renderer can skip chunks outside the view and buckets
//                       that face away from the camera.
//   VoxelMeshOptions  - cut-away height and face merging.
//   VoxelMesh         - the quads (CPU side), grouped by direction and chunk, with statistics.
//   buildVoxelMesh()  - meshes an octomap::OcTree: culls internal faces, merges coplanar ones.
//   quadCorners()     - a quad's four corners in metres, counter-clockwise seen from outside.
//
// Pruned coarse leaves (depth < 16) are expanded to finest-resolution cells, so a big leaf's
// faces are culled against small neighbours exactly. Free and unknown space is not meshed.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "voxbench/core/error.hpp"
#include "voxbench/core/geometry.hpp"

namespace octomap {
class OcTree;
}

namespace voxbench::render {

/// Face directions, index 2 * axis + (negative ? 1 : 0).
enum FaceDirection : int { kPosX = 0, kNegX, kPosY, kNegY, kPosZ, kNegZ };
inline constexpr int kFaceDirections = 6;

/// The axes spanned by faces of `axis` (0 x, 1 y, 2 z): u = y, x, x and v = z, z, y.
[[nodiscard]] constexpr int faceUAxis(int axis) noexcept {
  return axis == 0 ? 1 : 0;
}
[[nodiscard]] constexpr int faceVAxis(int axis) noexcept {
  return axis == 2 ? 1 : 2;
}

/// A rectangle of `width` x `height` cell faces (along the face's u and v axes) on the side
/// `direction` of the cells starting at cell (x, y, z). Cell indices are the mesh's level-of-
/// detail cells, offset so that world 0 is VoxelMesh::origin: a cell spans
/// [(i - origin) * resolution, (i + 1 - origin) * resolution) on each axis.
struct VoxelQuad {
  std::uint16_t x, y, z;
  std::uint16_t packed;  // bits 0-3: width - 1, 4-7: height - 1, 8-10: direction

  [[nodiscard]] int width() const noexcept { return (packed & 15) + 1; }
  [[nodiscard]] int height() const noexcept { return ((packed >> 4) & 15) + 1; }
  [[nodiscard]] int direction() const noexcept { return (packed >> 8) & 7; }
};
static_assert(sizeof(VoxelQuad) == 8);

/// The quads of one spatial chunk (up to 32^3 cells): those of direction d are
/// VoxelMesh::quads[first[d], first[d] + count[d]).
struct VoxelChunk {
  core::Aabb bounds{};  // of the chunk's meshed cells (m)
  std::array<std::uint32_t, kFaceDirections> first{};
  std::array<std::uint32_t, kFaceDirections> count{};
};

/// How to mesh a map.
struct VoxelMeshOptions {
  /// Cut-away: cells whose centre lies above this height (m) are hidden, exposing the cut.
  double cutAboveZ = std::numeric_limits<double>::infinity();
  /// Merge coplanar exposed faces into larger rectangles (greedy, within 16^3 blocks).
  bool mergeFaces = true;
  /// Level of detail: 0 meshes finest cells; level L meshes cells 2^L times larger, each
  /// occupied when any finest cell inside is (see chooseLodLevel()).
  int lodLevel = 0;
};

/// Exposed voxel faces as rectangles; each is drawn as two triangles, front faces outward.
/// The quads are stored direction by direction and, within a direction, chunk by chunk.
struct VoxelMesh {
  std::vector<VoxelQuad> quads;
  std::vector<VoxelChunk> chunks;
  core::Aabb bounds{};      // of the meshed (occupied, not cut) cells; empty() if none
  double resolution = 0.0;  // m, the meshed cell size (tree resolution * 2^lodLevel)
  int lodLevel = 0;
  int origin = 0;                // the cell index of world coordinate 0 (32768 >> lodLevel)
  std::size_t cells = 0;         // finest-resolution occupied cells meshed
  std::size_t exposedFaces = 0;  // cell faces that border non-occupied space

  [[nodiscard]] bool empty() const noexcept { return quads.empty(); }
  [[nodiscard]] std::size_t quadCount() const noexcept { return quads.size(); }
  [[nodiscard]] std::size_t triangleCount() const noexcept { return quads.size() * 2; }
  /// CPU bytes held by quads and chunks.
  [[nodiscard]] std::size_t memoryBytes() const noexcept {
    return quads.size() * sizeof(VoxelQuad) + chunks.size() * sizeof(VoxelChunk);
  }
};

/// The four corners (m) of `quad` of `mesh`, counter-clockwise seen from outside (the side its
/// direction points to); triangles (0, 1, 2) and (0, 2, 3). Pure; thread-safe.
[[nodiscard]] std::array<core::Vec3, 4> quadCorners(const VoxelMesh& mesh, const VoxelQuad& quad);

/// The outward unit normal of a face direction.
[[nodiscard]] core::Vec3 faceNormal(int direction);

/// Meshes the occupied leaves of `tree` (occupancy by the tree's own threshold), using up to
/// std::thread::hardware_concurrency() threads; the result does not depend on their number.
/// Errors when the mesh would exceed 2^32 vertices. Thread-safe for distinct trees; the tree
/// is only read.
[[nodiscard]] core::Result<VoxelMesh> buildVoxelMesh(const octomap::OcTree& tree,
                                                     const VoxelMeshOptions& options = {});

/// The bounds of the occupied leaves of `tree` below `cutAboveZ` (what buildVoxelMesh at level 0
/// would cover), without meshing; an empty optional-like Aabb (min > max) when none.
[[nodiscard]] core::Aabb occupiedBounds(const octomap::OcTree& tree,
                                        double cutAboveZ = std::numeric_limits<double>::infinity());

/// The coarsest level of detail whose cells still look at most `maxCellPixels` tall at
/// `distance` metres from a perspective camera of vertical fov `fovYDeg` (or an orthographic
/// one showing `orthoHeight` m when fovYDeg <= 0) in an image `imageHeight` pixels tall.
/// Level 0 when the finest cells are already that large. Pure; thread-safe.
[[nodiscard]] int chooseLodLevel(double resolution, double distance, double fovYDeg, double orthoHeight,
                                 int imageHeight, double maxCellPixels = 2.5);

}  // namespace voxbench::render
