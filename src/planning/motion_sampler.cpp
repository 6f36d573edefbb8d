#include "voxbench/planning/motion_sampler.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>

#include "voxbench/collision/checker.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/planning/space.hpp"
#include "voxbench/planning/validity.hpp"

namespace voxbench::planning {
namespace ob = ompl::base;

namespace {

// A uniformly random rotation (Shoemake's method) as roll, pitch, yaw into `p`.
void randomRotation(std::mt19937_64& rng, core::Pose& p) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double u1 = unit(rng), u2 = unit(rng) * 2 * M_PI, u3 = unit(rng) * 2 * M_PI;
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  const auto rpy =
      core::rollPitchYaw({b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3)});
  p.roll = rpy[0];
  p.pitch = rpy[1];
  p.yaw = rpy[2];
}

std::vector<core::Vec3> occupiedCentres(const env::Map& map) {
  const octomap::OcTree& tree = map.tree();
  std::vector<core::Vec3> out;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) out.push_back({it.getX(), it.getY(), it.getZ()});
  }
  return out;
}

double halfDiagonal(const core::BoxSize& b) {
  return 0.5 * std::sqrt(b.x * b.x + b.y * b.y + b.z * b.z);
}

}  // namespace

const char* motionKindName(MotionKind kind) noexcept {
  switch (kind) {
    case MotionKind::kOpenStraight:
      return "open-straight";
    case MotionKind::kOpenRotating:
      return "open-rotating";
    case MotionKind::kNearStraight:
      return "near-straight";
    case MotionKind::kNearRotating:
      return "near-rotating";
  }
  return "?";
}

double nearSurfaceZ(const env::Map& map, const collision::CollisionChecker& checker, std::uint64_t seed) {
  const core::Aabb& b = map.bounds();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0), yaw(-M_PI, M_PI);
  constexpr int kLevels = 24, kPoses = 400;
  double best = 0.5 * (b.min.z + b.max.z), bestScore = 2.0;
  for (int l = 0; l < kLevels; ++l) {
    const double z = b.min.z + (b.max.z - b.min.z) * (l + 0.5) / kLevels;
    int hits = 0;
    for (int i = 0; i < kPoses; ++i) {
      const core::Pose p{b.min.x + (b.max.x - b.min.x) * unit(rng),
                         b.min.y + (b.max.y - b.min.y) * unit(rng),
                         z,
                         0,
                         0,
                         yaw(rng)};
      hits += checker.collides(p) ? 1 : 0;
    }
    const double score = std::abs(static_cast<double>(hits) / kPoses - 1.0 / 3.0);
    if (score < bestScore) {
      bestScore = score;
      best = z;
    }
  }
  return best;
}

std::vector<MotionSample> sampleMotions(const PlanningContext& ctx, const env::Map& map, std::size_t count,
                                        double maxLength, std::uint64_t seed) {
  const bool planar = config::isPlanar(ctx.type);
  const ob::RealVectorBounds& bounds = planar ? ctx.space->as<ob::SE2StateSpace>()->getBounds()
                                              : ctx.space->as<ob::SE3StateSpace>()->getBounds();
  const double lo[3] = {bounds.low[0], bounds.low[1], planar ? ctx.robotZ : bounds.low[2]};
  const double hi[3] = {bounds.high[0], bounds.high[1], planar ? ctx.robotZ : bounds.high[2]};
  const double reach = halfDiagonal(ctx.validity->checker().box()) + map.resolution();
  // Near-surface starts: occupied cells within reach of the planar box's height (all of them in SE3).
  std::vector<core::Vec3> cells = occupiedCentres(map);
  if (planar) {
    std::vector<core::Vec3> level;
    for (const core::Vec3& c : cells) {
      if (std::abs(c.z - ctx.robotZ) <= reach) level.push_back(c);
    }
    if (!level.empty()) cells = std::move(level);
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0), sym(-1.0, 1.0), yaw(-M_PI, M_PI);
  std::uniform_int_distribution<std::size_t> pick(0, cells.empty() ? 0 : cells.size() - 1);
  auto clamp = [&](core::Pose& p) {
    p.x = std::clamp(p.x, lo[0], hi[0]);
    p.y = std::clamp(p.y, lo[1], hi[1]);
    p.z = std::clamp(p.z, lo[2], hi[2]);
  };
  std::vector<MotionSample> out;
  out.reserve(count);
  for (std::size_t n = 0; n < count; ++n) {
    const auto kind = static_cast<MotionKind>(n % 4);
    const bool near =
        (kind == MotionKind::kNearStraight || kind == MotionKind::kNearRotating) && !cells.empty();
    const bool rotating = kind == MotionKind::kOpenRotating || kind == MotionKind::kNearRotating;
    MotionSample m{};
    m.kind = kind;
    core::Pose& a = m.from;
    if (near) {
      const core::Vec3& c = cells[pick(rng)];
      a.x = c.x + reach * sym(rng);
      a.y = c.y + reach * sym(rng);
      a.z = c.z + reach * sym(rng);
    } else {
      a.x = lo[0] + (hi[0] - lo[0]) * unit(rng);
      a.y = lo[1] + (hi[1] - lo[1]) * unit(rng);
      a.z = lo[2] + (hi[2] - lo[2]) * unit(rng);
    }
    if (planar) {
      a.z = ctx.robotZ;
      a.yaw = yaw(rng);
    } else {
      randomRotation(rng, a);
    }
    clamp(a);
    core::Pose& b = m.to;
    b = a;
    const double length = unit(rng) < 0.1 ? 0.0 : maxLength * unit(rng);
    if (planar) {
      const double heading = yaw(rng);
      b.x += length * std::cos(heading);
      b.y += length * std::sin(heading);
      if (rotating) b.yaw = yaw(rng);
    } else {
      double d[3] = {sym(rng), sym(rng), sym(rng)};
      const double norm = std::max(1e-9, std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
      b.x += length * d[0] / norm;
      b.y += length * d[1] / norm;
      b.z += length * d[2] / norm;
      if (rotating) randomRotation(rng, b);
    }
    clamp(b);
    out.push_back(m);
  }
  return out;
}

}  // namespace voxbench::planning
