#pragma once
// voxbench::env 2.5D elevation: the top of the ground in each column of a map, built once.
//
// Index:
//   ElevationMap          - a grid of ground heights aligned with the OctoMap's columns.
//   ElevationMap::build() - scans the occupied leaves over an xy region: of a tree, a leaf list or
//                           a map (either).
//   kNoGround             - the height of a column with no occupied cell (a hole or unknown).
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

namespace octomap {
class OcTree;
}

namespace voxbench::env {

class Map;
struct OccupiedLeaves;

/// Height of a column without ground (NaN).
inline constexpr float kNoGround = std::numeric_limits<float>::quiet_NaN();

/// The ground surface: in each map column, the top of the lowest run of occupied cells (the
/// ground itself, not the tree crown or roof above a gap). Immutable after build(); thread-safe.
class ElevationMap {
 public:
  ElevationMap() = default;

  /// Builds the map over the columns of `tree` that meet the region [minx, maxx] x [miny, maxy].
  /// Reads every occupied leaf in the region (pruned leaves cover all their columns).
  [[nodiscard]] static ElevationMap build(const octomap::OcTree& tree, double minx, double miny, double maxx,
                                          double maxy);
  /// The same from the occupied leaves alone (every one, as the tree's own leaves): the same map.
  [[nodiscard]] static ElevationMap build(const OccupiedLeaves& leaves, double minx, double miny, double maxx,
                                          double maxy);
  /// From the map's tree, or its leaves when it holds no tree, over the region's part within the
  /// map's known cells (outside them, as outside the grid, there is no ground).
  [[nodiscard]] static ElevationMap build(const Map& map, double minx, double miny, double maxx, double maxy);
  /// The bytes build(map, ...) takes for the region, known before building.
  [[nodiscard]] static std::size_t estimateBytes(const Map& map, double minx, double miny, double maxx,
                                                 double maxy);

  [[nodiscard]] double resolution() const noexcept { return resolution_; }
  [[nodiscard]] int cellsX() const noexcept { return nx_; }
  [[nodiscard]] int cellsY() const noexcept { return ny_; }
  /// Metric x of column i's centre (and y of row j's).
  [[nodiscard]] double centreX(int i) const noexcept { return (i0_ + i + 0.5) * resolution_; }
  [[nodiscard]] double centreY(int j) const noexcept { return (j0_ + j + 0.5) * resolution_; }
  /// The column holding (x, y), or false outside the grid.
  [[nodiscard]] bool cellOf(double x, double y, int& i, int& j) const noexcept {
    i = static_cast<int>(std::floor(x / resolution_)) - i0_;
    j = static_cast<int>(std::floor(y / resolution_)) - j0_;
    return i >= 0 && j >= 0 && i < nx_ && j < ny_;
  }
  /// The ground's top (m) in column (i, j), or kNoGround (NaN). (i, j) must be in the grid.
  [[nodiscard]] float at(int i, int j) const noexcept {
    return heights_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) +
                    static_cast<std::size_t>(i)];
  }
  /// The ground's top under (x, y); nullopt outside the grid or where there is no ground.
  [[nodiscard]] std::optional<double> heightAt(double x, double y) const noexcept {
    int i = 0, j = 0;
    if (!cellOf(x, y, i, j)) return std::nullopt;
    const float h = at(i, j);
    if (std::isnan(h)) return std::nullopt;
    return h;
  }
  /// Columns with no ground.
  [[nodiscard]] std::size_t holes() const noexcept { return holes_; }
  [[nodiscard]] std::size_t memoryBytes() const noexcept { return heights_.size() * sizeof(float); }

 private:
  static ElevationMap grid(double resolution, double minx, double miny, double maxx, double maxy);
  void stamp(const int key[3], int size) noexcept;  // an occupied leaf: its lowest key, cells per side
  void finish() noexcept;

  double resolution_ = 0.0;
  int i0_ = 0, j0_ = 0;  // cell index of column 0 (cell i spans [i res, (i + 1) res))
  int nx_ = 0, ny_ = 0;
  std::vector<float> heights_;
  std::size_t holes_ = 0;
};

}  // namespace voxbench::env
