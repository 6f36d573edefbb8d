#include "voxbench/env/elevation.hpp"

#include <octomap/OcTree.h>

#include <algorithm>

namespace voxbench::env {

ElevationMap ElevationMap::build(const octomap::OcTree& tree, double minx, double miny, double maxx,
                                 double maxy) {
  ElevationMap m;
  const double res = tree.getResolution();
  m.resolution_ = res;
  m.i0_ = static_cast<int>(std::floor(minx / res));
  m.j0_ = static_cast<int>(std::floor(miny / res));
  m.nx_ = std::max(0, static_cast<int>(std::floor(maxx / res)) - m.i0_ + 1);
  m.ny_ = std::max(0, static_cast<int>(std::floor(maxy / res)) - m.j0_ + 1);
  m.heights_.assign(static_cast<std::size_t>(m.nx_) * static_cast<std::size_t>(m.ny_), kNoGround);
  if (m.heights_.empty() || tree.getRoot() == nullptr) {
    m.holes_ = m.heights_.size();
    return m;
  }
  const int offset = tree.coordToKey(0.0);  // key of cell index 0
  double zmin = 0, zmax = 0, unused = 0;
  tree.getMetricMin(unused, unused, zmin);
  tree.getMetricMax(unused, unused, zmax);
  const octomap::point3d lo(static_cast<float>(minx), static_cast<float>(miny),
                            static_cast<float>(zmin - res));
  const octomap::point3d hi(static_cast<float>(maxx), static_cast<float>(maxy),
                            static_cast<float>(zmax + res));
  // While scanning, heights_ holds the key just above the lowest run (a float holds any 16-bit key
  // exactly). The tree visits the leaves over one column in increasing z (a child's z bit is its
  // index's highest), so one pass finds the lowest run and where it ends.
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const octomap::OcTreeKey k = it.getIndexKey();
    const int size = 1 << (tree.getTreeDepth() - it.getDepth());
    const int ia = std::max(0, k[0] - offset - m.i0_), ib = std::min(m.nx_, k[0] - offset - m.i0_ + size);
    const int ja = std::max(0, k[1] - offset - m.j0_), jb = std::min(m.ny_, k[1] - offset - m.j0_ + size);
    const auto z0 = static_cast<float>(k[2]), z1 = static_cast<float>(k[2] + size);
    for (int j = ja; j < jb; ++j) {
      float* row = &m.heights_[static_cast<std::size_t>(j) * static_cast<std::size_t>(m.nx_)];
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
  for (float& h : m.heights_) {
    if (std::isnan(h)) {
      ++m.holes_;
    } else {
      h = static_cast<float>((static_cast<double>(h) - offset) * res);
    }
  }
  return m;
}

}  // namespace voxbench::env
