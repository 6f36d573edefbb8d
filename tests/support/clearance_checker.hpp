#pragma once
// Test support: a collision checker whose clearance() is computed by brute force over the map's
// occupied leaves (each an axis-aligned cube), bucketed so that maps of a few 10^5 cells stay quick.
// collides() is another checker's (the real one); clearance() is the exact distance from the box's
// bounding sphere to the nearest occupied cube, less 1e-9 m, up to a cap (beyond it: the cap);
// planarClearance() the exact horizontal distance from the footprint's circle to the nearest cube
// that meets the box's z band (grown by 1e-9 m), less 1e-9 m, up to the cap.
#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>
#include <vector>

#include "voxbench/collision/checker.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::testing {

class ExactClearanceChecker final : public collision::CollisionChecker {
 public:
  /// `inner` answers collides(); `cap` (m) bounds the search (clearance() never exceeds it).
  ExactClearanceChecker(const env::Map& map, const collision::CollisionChecker& inner, double cap = 1.0)
      : inner_(inner), cap_(cap) {
    const core::BoxSize b = inner.box();
    radius_ = 0.5 * std::sqrt(b.x * b.x + b.y * b.y + b.z * b.z);
    bucket_ = std::max(0.5, map.resolution() * 4);
    reach_ = radius_ + cap_;
    const octomap::OcTree& tree = map.tree();
    const core::Aabb& box = map.bounds();
    origin_ = {box.min.x - bucket_, box.min.y - bucket_, box.min.z - bucket_};
    dims_ = {static_cast<int>(std::ceil((box.max.x - origin_[0]) / bucket_)) + 2,
             static_cast<int>(std::ceil((box.max.y - origin_[1]) / bucket_)) + 2,
             static_cast<int>(std::ceil((box.max.z - origin_[2]) / bucket_)) + 2};
    buckets_.resize(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2]);
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      if (!tree.isNodeOccupied(*it)) continue;
      const Cube c{{it.getX(), it.getY(), it.getZ()}, 0.5 * it.getSize()};
      const long long i = index(cell(c.centre[0], 0), cell(c.centre[1], 1), cell(c.centre[2], 2));
      if (c.half > bucket_ || i < 0) {
        big_.push_back(c);
      } else {
        buckets_[static_cast<std::size_t>(i)].push_back(c);
      }
    }
    // Bucket offsets by a lower bound on the distance from a point of bucket 0 to a cube centred in
    // the other (cube halves <= one bucket), nearest first: the query stops at the first too far.
    const int span = static_cast<int>(std::ceil((reach_ + bucket_) / bucket_));
    for (int dx = -span; dx <= span; ++dx)
      for (int dy = -span; dy <= span; ++dy)
        for (int dz = -span; dz <= span; ++dz) {
          auto gap = [&](int d) { return std::max(0, std::abs(d) - 2) * bucket_; };
          const double lb = std::sqrt(gap(dx) * gap(dx) + gap(dy) * gap(dy) + gap(dz) * gap(dz));
          if (lb < reach_) offsets_.push_back({{dx, dy, dz}, lb});
        }
    std::sort(offsets_.begin(), offsets_.end(), [](const Offset& x, const Offset& y) { return x.lb < y.lb; });
    footprint_ = 0.5 * std::hypot(b.x, b.y);
    const int span2 = static_cast<int>(std::ceil((footprint_ + cap_ + bucket_) / bucket_));
    for (int dx = -span2; dx <= span2; ++dx)
      for (int dy = -span2; dy <= span2; ++dy) {
        auto gap = [&](int d) { return std::max(0, std::abs(d) - 2) * bucket_; };
        const double lb = std::hypot(gap(dx), gap(dy));
        if (lb < footprint_ + cap_) offsets2_.push_back({{dx, dy, 0}, lb});
      }
    std::sort(offsets2_.begin(), offsets2_.end(),
              [](const Offset& x, const Offset& y) { return x.lb < y.lb; });
  }

  [[nodiscard]] bool collides(const core::Pose& pose) const override { return inner_.collides(pose); }
  [[nodiscard]] core::BoxSize box() const noexcept override { return inner_.box(); }
  [[nodiscard]] std::string_view name() const noexcept override { return "exact-clearance"; }

  [[nodiscard]] double planarClearance(const core::Pose& pose) const noexcept override {
    if (pose.roll != 0.0 || pose.pitch != 0.0) return clearance(pose);
    const double zLo = pose.z - 0.5 * inner_.box().z - 1e-9, zHi = pose.z + 0.5 * inner_.box().z + 1e-9;
    const double p[2] = {pose.x, pose.y};
    double best = footprint_ + cap_;
    auto consider = [&](const Cube& c) {
      if (c.centre[2] + c.half < zLo || c.centre[2] - c.half > zHi) return;
      double s = 0;
      for (int d = 0; d < 2; ++d) {
        const double g = std::max(0.0, std::abs(p[d] - c.centre[d]) - c.half);
        s += g * g;
      }
      best = std::min(best, std::sqrt(s));
    };
    for (const Cube& c : big_) consider(c);
    const int k[2] = {cell(p[0], 0), cell(p[1], 1)};
    // Cubes in a bucket have their centres in it and halves of at most one bucket.
    const int z0 = std::max(cell(zLo, 2) - 1, 0), z1 = std::min(cell(zHi, 2) + 1, dims_[2] - 1);
    for (const Offset& o : offsets2_) {
      if (o.lb >= best) break;
      for (int z = z0; z <= z1; ++z) {
        const long long i = index(k[0] + o.d[0], k[1] + o.d[1], z);
        if (i < 0) continue;
        for (const Cube& c : buckets_[static_cast<std::size_t>(i)]) consider(c);
      }
    }
    return std::max(0.0, best - footprint_ - 1e-9);
  }

  [[nodiscard]] double clearance(const core::Pose& pose) const noexcept override {
    const double p[3] = {pose.x, pose.y, pose.z};
    double best = reach_;  // distance from the centre to the nearest cube, capped
    for (const Cube& c : big_) best = std::min(best, distance(p, c));
    const int k[3] = {cell(p[0], 0), cell(p[1], 1), cell(p[2], 2)};
    for (const Offset& o : offsets_) {
      if (o.lb >= best) break;
      const long long i = index(k[0] + o.d[0], k[1] + o.d[1], k[2] + o.d[2]);
      if (i < 0) continue;
      for (const Cube& c : buckets_[static_cast<std::size_t>(i)]) best = std::min(best, distance(p, c));
    }
    return std::max(0.0, best - radius_ - 1e-9);
  }

 private:
  struct Cube {
    std::array<double, 3> centre;
    double half;
  };
  struct Offset {
    std::array<int, 3> d;
    double lb;
  };
  static double distance(const double p[3], const Cube& c) {
    double s = 0;
    for (int d = 0; d < 3; ++d) {
      const double g = std::max(0.0, std::abs(p[d] - c.centre[d]) - c.half);
      s += g * g;
    }
    return std::sqrt(s);
  }
  [[nodiscard]] int cell(double v, int axis) const {
    const double f = std::floor((v - origin_[axis]) / bucket_);
    return f < -1e6 ? -1000000 : (f > 1e6 ? 1000000 : static_cast<int>(f));
  }
  [[nodiscard]] long long index(int x, int y, int z) const {
    if (x < 0 || y < 0 || z < 0 || x >= dims_[0] || y >= dims_[1] || z >= dims_[2]) return -1;
    return x + static_cast<long long>(dims_[0]) * (y + static_cast<long long>(dims_[1]) * z);
  }

  const collision::CollisionChecker& inner_;
  double cap_, radius_ = 0, bucket_ = 0.5, reach_ = 0;
  std::array<double, 3> origin_{};
  std::array<int, 3> dims_{};
  std::vector<std::vector<Cube>> buckets_;
  std::vector<Cube> big_;  // pruned leaves wider than a bucket, or outside the grid: always tested
  std::vector<Offset> offsets_;
  std::vector<Offset> offsets2_;  // (dx, dy) bucket offsets for the planar search, nearest first
  double footprint_ = 0;
};

}  // namespace voxbench::testing
