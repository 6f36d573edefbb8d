#pragma once
// voxbench::env: an OctoMap loaded from disk, with its bounds and statistics.
//
// Index:
//   MapStats   - resolution, extent, leaf/occupied counts, memory.
//   Map        - owns the octomap::OcTree (shared with FCL), or only its occupied leaves; const
//                queries are thread-safe.
//   occupiedLeaves() - a map's occupied leaves, held or collected from its tree.
//   LoadOptions, loadMap() - .bt (OcTree or ColorOcTree header) and .ot files; clear errors
//                otherwise; memory estimated before anything is built.
//   availableMemoryBytes() - what /proc/meminfo says is available now.
#include <cassert>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "voxbench/core/error.hpp"
#include "voxbench/core/geometry.hpp"
#include "voxbench/env/leaves.hpp"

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
  std::size_t memoryBytes = 0;  // tree.memoryUsage(), or the occupied leaves' bytes without a tree
  std::string headerId;         // the file's `id` line (OcTree, ColorOcTree, ...)
  /// Occupied leaves below an inner node that is not occupied: stale inner nodes (some public
  /// .ot files mark every inner node free). FCL and the voxel checker never reach them.
  std::size_t hiddenOccupiedLeaves = 0;
  bool innerRepaired = false;  // loaded with LoadOptions::updateInnerOccupancy
  bool treeKept = true;        // false: loaded with LoadOptions::keepTree false (leaves only)
};

/// How loadMap() treats the tree it read.
struct LoadOptions {
  /// Recompute every inner node from its children (OctoMap's updateInnerOccupancy()): the
  /// config's `map_repair: update_inner_occupancy`.
  bool updateInnerOccupancy = false;
  /// False: the map keeps only its occupied leaves (a .bt is decoded straight from its bytes, an
  /// .ot's tree is freed once they are taken). Enough for the voxel checker and the elevation map,
  /// at a fraction of the OcTree's memory; FCL, the renderer and occupiedAt() need the tree.
  bool keepTree = true;
  /// Refuse, before building anything, a map whose estimated memory exceeds this (bytes; 0: the
  /// memory available now).
  std::size_t memoryLimitBytes = 0;
};

/// Resident bytes per OcTree node, allocator overhead included: the peak RSS of `voxbench info` on
/// the 1000 x 1000 m world at 0.2 m (1,923,240 KiB for 36,559,490 nodes).
inline constexpr double kBytesPerTreeNode = 54.0;

/// The bytes loadMap() will take for a file whose header declares `nodes` nodes in `dataBytes`.
[[nodiscard]] std::size_t estimateLoadBytes(std::size_t nodes, std::uint64_t dataBytes,
                                            bool keepTree) noexcept;

/// An occupancy map. Immutable after loading; every const member is thread-safe.
class Map {
 public:
  /// Takes shared ownership of `tree` (FCL's fcl::OcTree wants a shared_ptr).
  Map(std::shared_ptr<const octomap::OcTree> tree, std::filesystem::path source, std::string headerId,
      bool innerRepaired = false);
  /// A map without its tree: its occupied leaves and the statistics the tree had.
  Map(std::shared_ptr<const OccupiedLeaves> leaves, std::filesystem::path source, MapStats stats);

  /// False for a map loaded with LoadOptions::keepTree false.
  [[nodiscard]] bool hasTree() const noexcept { return tree_ != nullptr; }
  /// The tree; only with hasTree().
  [[nodiscard]] const octomap::OcTree& tree() const noexcept {
    assert(tree_ != nullptr);
    return *tree_;
  }
  /// The occupied leaves of a map without a tree (null with one: see occupiedLeaves()).
  [[nodiscard]] const std::shared_ptr<const OccupiedLeaves>& heldLeaves() const noexcept { return leaves_; }
  [[nodiscard]] const std::shared_ptr<const octomap::OcTree>& sharedTree() const noexcept { return tree_; }
  [[nodiscard]] const std::filesystem::path& source() const noexcept { return source_; }
  [[nodiscard]] const MapStats& stats() const noexcept { return stats_; }
  [[nodiscard]] double resolution() const noexcept { return stats_.resolution; }
  [[nodiscard]] const core::Aabb& bounds() const noexcept { return stats_.bounds; }

  /// True when the leaf containing `p` is occupied (FCL's threshold); false for free/unknown.
  /// Only with hasTree().
  [[nodiscard]] bool occupiedAt(const core::Vec3& p) const;

 private:
  std::shared_ptr<const octomap::OcTree> tree_;
  std::shared_ptr<const OccupiedLeaves> leaves_;
  std::filesystem::path source_;
  MapStats stats_;
};

/// The map's occupied leaves: those it holds, or collected from its tree now.
[[nodiscard]] std::shared_ptr<const OccupiedLeaves> occupiedLeaves(const Map& map);

/// Loads a .bt or .ot OctoMap. Errors name the file and say what was wrong (missing, not a
/// regular file, not an OctoMap, truncated, unsupported tree type, a resolution out of range, more
/// memory than the limit: with the estimate).
[[nodiscard]] core::Result<Map> loadMap(const std::filesystem::path& path, LoadOptions options = {});

/// MemAvailable from /proc/meminfo, in bytes (0 when unknown).
[[nodiscard]] std::size_t availableMemoryBytes();

/// "" for a map without stale inner nodes, else the warning for the user ("N occupied leaves are
/// invisible to FCL because their parents are marked free; ...").
[[nodiscard]] std::string staleInnerWarning(const Map& map);

/// Human-readable multi-line summary (for `voxbench info`).
[[nodiscard]] std::string describe(const Map& map);

}  // namespace voxbench::env
