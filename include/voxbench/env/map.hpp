#pragma once
// voxbench::env: an OctoMap loaded from disk, with its bounds and statistics.
//
// Index:
//   MapStats   - resolution, extent, leaf/occupied counts, memory.
//   Map        - owns the octomap::OcTree (shared with FCL); const queries are thread-safe.
//   loadMap()  - .bt (OcTree or ColorOcTree header) and .ot files; clear errors otherwise.
#include <filesystem>
#include <memory>
#include <string>

#include "voxbench/core/error.hpp"
#include "voxbench/core/geometry.hpp"

namespace octomap {
class OcTree;
}

namespace voxbench::env {

struct MapStats {
  double resolution = 0.0;         // m
  core::Aabb bounds{};             // metric bounding box of all known leaves, m
  std::size_t nodes = 0;           // tree.size()
  std::size_t leaves = 0;          // leaf iterations (pruned leaves count once)
  std::size_t occupiedLeaves = 0;  // leaves with isNodeOccupied()
  std::size_t freeLeaves = 0;
  double occupiedVolume = 0.0;  // m^3
  std::size_t memoryBytes = 0;  // tree.memoryUsage()
  std::string headerId;         // the file's `id` line (OcTree, ColorOcTree, ...)
  /// Occupied leaves below an inner node that is not occupied: stale inner nodes (some public
  /// .ot files mark every inner node free). FCL and the voxel checker never reach them.
  std::size_t hiddenOccupiedLeaves = 0;
  bool innerRepaired = false;  // loaded with LoadOptions::updateInnerOccupancy
};

/// How loadMap() treats the tree it read.
struct LoadOptions {
  /// Recompute every inner node from its children (OctoMap's updateInnerOccupancy()): the
  /// config's `map_repair: update_inner_occupancy`.
  bool updateInnerOccupancy = false;
};

/// An occupancy map. Immutable after loading; every const member is thread-safe.
class Map {
 public:
  /// Takes shared ownership of `tree` (FCL's fcl::OcTree wants a shared_ptr).
  Map(std::shared_ptr<const octomap::OcTree> tree, std::filesystem::path source, std::string headerId,
      bool innerRepaired = false);

  [[nodiscard]] const octomap::OcTree& tree() const noexcept { return *tree_; }
  [[nodiscard]] const std::shared_ptr<const octomap::OcTree>& sharedTree() const noexcept { return tree_; }
  [[nodiscard]] const std::filesystem::path& source() const noexcept { return source_; }
  [[nodiscard]] const MapStats& stats() const noexcept { return stats_; }
  [[nodiscard]] double resolution() const noexcept { return stats_.resolution; }
  [[nodiscard]] const core::Aabb& bounds() const noexcept { return stats_.bounds; }

  /// True when the leaf containing `p` is occupied (FCL's threshold); false for free/unknown.
  [[nodiscard]] bool occupiedAt(const core::Vec3& p) const;

 private:
  std::shared_ptr<const octomap::OcTree> tree_;
  std::filesystem::path source_;
  MapStats stats_;
};

/// Loads a .bt or .ot OctoMap. Errors name the file and say what was wrong (missing, not an
/// OctoMap, truncated, unsupported tree type).
[[nodiscard]] core::Result<Map> loadMap(const std::filesystem::path& path, LoadOptions options = {});

/// "" for a map without stale inner nodes, else the warning for the user ("N occupied leaves are
/// invisible to FCL because their parents are marked free; ...").
[[nodiscard]] std::string staleInnerWarning(const Map& map);

/// Human-readable multi-line summary (for `voxbench info`).
[[nodiscard]] std::string describe(const Map& map);

}  // namespace voxbench::env
