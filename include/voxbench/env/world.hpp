#pragma once
// voxbench::env procedural outdoor worlds: the paper's kind of Gazebo world as an OctoMap.
//
// Index:
//   WorldDensities   - objects per hectare, one per kind.
//   WorldSpec        - seed, size, resolution, ground relief, densities.
//   WorldObjectKind  - ramp, house, lamp post, row of plants, tree.
//   WorldObject      - one placed object: kind and metric bounds (construction metadata).
//   WorldEstimate    - occupied cells and OcTree bytes a spec will take, known before building.
//   estimateWorld()  - the estimate (kBytesPerOccupiedLeaf per cell, measured).
//   generateWorld()  - builds the OcTree; the same spec gives the same tree, bit for bit.
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "voxbench/core/error.hpp"
#include "voxbench/core/geometry.hpp"

namespace octomap {
class OcTree;
}

namespace voxbench::env {

/// Objects per hectare (10,000 m^2). Counts are rounded; 0 leaves a kind out.
struct WorldDensities {
  double houses = 1.5;
  double lamps = 5.0;
  double plants = 1.0;  // fields of plant rows
  double trees = 8.0;
  double ramps = 1.5;  // raised platforms with a ramp at each end
};

/// A world of sizeX x sizeY metres centred on the origin (x in [-sizeX/2, sizeX/2], ...).
struct WorldSpec {
  std::uint64_t seed = 1;
  double sizeX = 200.0, sizeY = 100.0;  // m
  double resolution = 0.2;              // m, the OctoMap's leaf size
  double hillAmplitude = 1.0;           // m, peak height of the ground's noise
  double hillWavelength = 60.0;         // m, the noise's longest wavelength
  WorldDensities density{};
};

enum class WorldObjectKind { Ramp, House, LampPost, PlantRows, Tree };
inline constexpr int kWorldObjectKinds = 5;

/// "ramp", "house", "lamp_post", "plant_rows", "tree".
[[nodiscard]] std::string_view kindName(WorldObjectKind kind) noexcept;

/// One object as placed: its kind and the metric box it occupies (ramps: their footprint, from
/// the ground below up to their top).
struct WorldObject {
  WorldObjectKind kind = WorldObjectKind::Tree;
  core::Aabb bounds{};
};

/// What a spec costs, known before anything is built.
struct WorldEstimate {
  std::size_t columns = 0;        // ground columns (cells in x times cells in y)
  std::size_t occupiedCells = 0;  // upper estimate of occupied leaves before pruning
  std::size_t treeBytes = 0;      // occupiedCells x kBytesPerOccupiedLeaf: the tree's resident bytes
};

/// Resident bytes per occupied cell of a generated world: its nodes, the inner nodes above them
/// and the allocator's overhead on each (OcTree::memoryUsage() counts about 60% of it). Measured
/// as `voxbench world`'s peak RSS per cell written on a 1000 x 1000 m world at 0.2 m.
inline constexpr double kBytesPerOccupiedLeaf = 70.0;

/// A generated world: the tree (occupied leaves only, at the clamping maximum, inner nodes
/// updated and pruned) and what was placed in it.
struct World {
  std::shared_ptr<octomap::OcTree> tree;
  std::vector<WorldObject> objects;
  std::size_t occupiedCells = 0;  // cell writes before pruning (a cell two parts share counts twice)
};

/// The estimate for `spec` (no allocation beyond a few bytes).
[[nodiscard]] WorldEstimate estimateWorld(const WorldSpec& spec);

/// Builds the world. Errors for a non-positive size or resolution, or a negative density.
/// Deterministic: the same spec gives the same tree (and the same .bt bytes).
[[nodiscard]] core::Result<World> generateWorld(const WorldSpec& spec);

}  // namespace voxbench::env
