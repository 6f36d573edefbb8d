#include "voxbench/env/elevation.hpp"

#include <octomap/OcTree.h>

#include <algorithm>

#include "voxbench/env/map.hpp"

namespace voxbench::env {

ElevationMap ElevationMap::grid(double resolution, double minx, double miny, double maxx, double maxy) {
  ElevationMap m;
  m.resolution_ = resolution;
  m.i0_ = static_cast<int>(std::floor(minx / resolution));
  m.j0_ = static_cast<int>(std::floor(miny / resolution));
  m.nx_ = std::max(0, static_cast<int>(std::floor(maxx / resolution)) - m.i0_ + 1);
  m.ny_ = std::max(0, static_cast<int>(std::floor(maxy / resolution)) - m.j0_ + 1);
  m.heights_.assign(static_cast<std::size_t>(m.nx_) * static_cast<std::size_t>(m.ny_), kNoGround);
  return m;
}

// While scanning, heights_ holds the key just above the lowest run (a float holds any 16-bit key
// exactly). Leaves come in the tree's depth-first order, which visits the leaves over one column in
// increasing z (a child's z bit is its index's highest), so one pass finds the lowest run and where
// it ends.
void ElevationMap::stamp(const int key[3], int size) noexcept {
  constexpr int kOffset = 1 << (kTreeDepth - 1);  // key of cell index 0
  const int ia = std::max(0, key[0] - kOffset - i0_), ib = std::min(nx_, key[0] - kOffset - i0_ + size);
  const int ja = std::max(0, key[1] - kOffset - j0_), jb = std::min(ny_, key[1] - kOffset - j0_ + size);
  const auto z0 = static_cast<float>(key[2]), z1 = static_cast<float>(key[2] + size);
  for (int j = ja; j < jb; ++j) {
    float* row = &heights_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_)];
    for (int i = ia; i < ib; ++i) {
      float& top = row[i];
      if (std::isnan(top)) {
        top = z1;
      } else if (z0 <= top) {
        top = std::max(top, z1);
      }
    }
  }
}

void ElevationMap::finish() noexcept {
  constexpr int kOffset = 1 << (kTreeDepth - 1);
  for (float& h : heights_) {
    if (std::isnan(h)) {
      ++holes_;
    } else {
      h = static_cast<float>((static_cast<double>(h) - kOffset) * resolution_);
    }
  }
}

ElevationMap ElevationMap::build(const octomap::OcTree& tree, double minx, double miny, double maxx,
                                 double maxy) {
  ElevationMap m = grid(tree.getResolution(), minx, miny, maxx, maxy);
  if (!m.heights_.empty() && tree.getRoot() != nullptr) {
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      if (!tree.isNodeOccupied(*it)) continue;
      const octomap::OcTreeKey k = it.getIndexKey();
      const int key[3] = {k[0], k[1], k[2]};
      m.stamp(key, 1 << (tree.getTreeDepth() - it.getDepth()));
    }
  }
  m.finish();
  return m;
}

ElevationMap ElevationMap::build(const OccupiedLeaves& leaves, double minx, double miny, double maxx,
                                 double maxy) {
  ElevationMap m = grid(leaves.resolution, minx, miny, maxx, maxy);
  if (!m.heights_.empty()) {
    for (const OccupiedLeaf& l : leaves.leaves) {
      const int key[3] = {l.key[0], l.key[1], l.key[2]};
      m.stamp(key, l.size());
    }
  }
  m.finish();
  return m;
}

namespace {

// The region within the map's known cells (beyond them no column holds ground); false when none.
bool clampToMap(const Map& map, double& minx, double& miny, double& maxx, double& maxy) noexcept {
  const core::Aabb& b = map.bounds();
  minx = std::max(minx, b.min.x);
  miny = std::max(miny, b.min.y);
  maxx = std::min(maxx, b.max.x);
  maxy = std::min(maxy, b.max.y);
  return minx <= maxx && miny <= maxy;
}

}  // namespace

ElevationMap ElevationMap::build(const Map& map, double minx, double miny, double maxx, double maxy) {
  if (!clampToMap(map, minx, miny, maxx, maxy)) return ElevationMap{};
  if (map.hasTree()) return build(map.tree(), minx, miny, maxx, maxy);
  return build(*map.heldLeaves(), minx, miny, maxx, maxy);
}

std::size_t ElevationMap::estimateBytes(const Map& map, double minx, double miny, double maxx, double maxy) {
  if (!clampToMap(map, minx, miny, maxx, maxy)) return 0;
  const double res = map.resolution();
  const double cells = (std::floor(maxx / res) - std::floor(minx / res) + 1) *
                       (std::floor(maxy / res) - std::floor(miny / res) + 1);
  return static_cast<std::size_t>(cells * sizeof(float));
}

}  // namespace voxbench::env
