#pragma once
// voxbench::render voxel surface meshes: the exposed faces of an OcTree's occupied voxels.
//
// Index:
//   VoxelVertex       - position (m) and an axis normal; 16 bytes.
//   VoxelMeshOptions  - cut-away height and face merging.
//   VoxelMesh         - triangle mesh (CPU side) with bounds and statistics.
//   buildVoxelMesh()  - meshes an octomap::OcTree: culls internal faces, merges coplanar ones.
//
// Pruned coarse leaves (depth < 16) are expanded to finest-resolution cells, so a big leaf's
// faces are culled against small neighbours exactly. Free and unknown space is not meshed.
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

/// One mesh vertex: world position in metres and the face normal (unit axis, as int8).
struct VoxelVertex {
  float x = 0.0f, y = 0.0f, z = 0.0f;
  std::int8_t nx = 0, ny = 0, nz = 0, pad = 0;
};
static_assert(sizeof(VoxelVertex) == 16);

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

/// A triangle mesh of exposed voxel faces; counter-clockwise front faces, normals outward.
struct VoxelMesh {
  std::vector<VoxelVertex> vertices;
  std::vector<std::uint32_t> indices;  // 6 per quad
  core::Aabb bounds{};                 // of the meshed (occupied, not cut) cells; empty() if none
  double resolution = 0.0;             // m, the meshed cell size (tree resolution * 2^lodLevel)
  int lodLevel = 0;
  std::size_t cells = 0;         // finest-resolution occupied cells meshed
  std::size_t exposedFaces = 0;  // cell faces that border non-occupied space
  std::size_t quads = 0;         // rectangles emitted after merging

  [[nodiscard]] bool empty() const noexcept { return indices.empty(); }
  [[nodiscard]] std::size_t triangleCount() const noexcept { return indices.size() / 3; }
  /// CPU bytes held by vertices and indices.
  [[nodiscard]] std::size_t memoryBytes() const noexcept {
    return vertices.size() * sizeof(VoxelVertex) + indices.size() * sizeof(std::uint32_t);
  }
};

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
