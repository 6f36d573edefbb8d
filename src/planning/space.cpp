#include "voxbench/planning/space.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>

#include "voxbench/planning/terrain.hpp"
#include "voxbench/planning/validity.hpp"

namespace voxbench::planning {
namespace ob = ompl::base;
using config::SpaceType;

namespace {

// A Dubins or Reeds-Shepp space whose distance() remembers its recent answers, per thread: the
// same value for the same two states, without solving the curve again. RRT* asks for a pair
// more than once an iteration (the nearest-neighbour search, then the motion cost of each of the
// k nearest, the steering distance). The key is both states' x, y, yaw and the space's turning
// radius (and Dubins' symmetry), bit for bit.
template <typename Base>
class RememberingSpace final : public Base {
 public:
  using Base::Base;

  double distance(const ob::State* a, const ob::State* b) const override {
    const auto* sa = a->as<ob::SE2StateSpace::StateType>();
    const auto* sb = b->as<ob::SE2StateSpace::StateType>();
    Key k{{sa->getX(), sa->getY(), sa->getYaw(), sb->getX(), sb->getY(), sb->getYaw(), this->rho_,
           symmetric()}};
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (double v : k.v) h = (h ^ std::bit_cast<std::uint64_t>(v)) * 0xff51afd7ed558ccdull;
    Entry& e = table()[(h ^ (h >> 29)) % kEntries];
    if (e.used && std::memcmp(e.key.v.data(), k.v.data(), sizeof k.v) == 0) return e.distance;
    e.key = k;
    e.distance = Base::distance(a, b);
    e.used = true;
    return e.distance;
  }

 private:
  static constexpr std::size_t kEntries = 4096;
  struct Key {
    std::array<double, 8> v;
  };
  struct Entry {
    Key key{};
    double distance = 0.0;
    bool used = false;
  };
  double symmetric() const {
    if constexpr (std::is_same_v<Base, ob::DubinsStateSpace>) {
      return this->isSymmetric_ ? 1.0 : 0.0;
    } else {
      return 0.0;
    }
  }
  static std::array<Entry, kEntries>& table() {
    thread_local std::array<Entry, kEntries> t{};
    return t;
  }
};

}  // namespace

std::uint64_t PlanningContext::checks() const noexcept {
  return (validity ? validity->checks() : 0) + (terrainValidity ? terrainValidity->checks() : 0);
}

MotionStats PlanningContext::motionStats() const noexcept {
  return motion ? motion->stats() : MotionStats{};
}

double sweepRadius(SpaceType type, const core::BoxSize& box) noexcept {
  return type == SpaceType::SE3 ? 0.5 * std::sqrt(box.x * box.x + box.y * box.y + box.z * box.z)
                                : 0.5 * std::hypot(box.x, box.y);
}

std::unique_ptr<PlanningContext> makeContext(SpaceType type, const config::BenchmarkConfig& config,
                                             const collision::CollisionChecker& checker, double mapResolution,
                                             const TerrainModel* terrain, MotionCheck motionCheck) {
  auto ctx = std::make_unique<PlanningContext>();
  ctx->type = type;
  ctx->robotZ = config.robotZ;
  ctx->motionResolution = config.motionCheckResolution > 0 ? config.motionCheckResolution : mapResolution;
  const config::Bounds& b = config.bounds;

  if (type == SpaceType::SE3) {
    auto se3 = std::make_shared<ob::SE3StateSpace>();
    ob::RealVectorBounds bounds(3);
    bounds.setLow(0, b.minx);
    bounds.setHigh(0, b.maxx);
    bounds.setLow(1, b.miny);
    bounds.setHigh(1, b.maxy);
    bounds.setLow(2, b.minz);
    bounds.setHigh(2, b.maxz);
    se3->setBounds(bounds);
    ctx->space = se3;
  } else {
    std::shared_ptr<ob::SE2StateSpace> se2;
    if (type == SpaceType::Dubins) {
      se2 = std::make_shared<RememberingSpace<ob::DubinsStateSpace>>(config.minTurningRadius);
    } else if (type == SpaceType::Reeds) {
      se2 = std::make_shared<RememberingSpace<ob::ReedsSheppStateSpace>>(config.minTurningRadius);
    } else {
      se2 = std::make_shared<ob::SE2StateSpace>();
    }
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, b.minx);
    bounds.setHigh(0, b.maxx);
    bounds.setLow(1, b.miny);
    bounds.setHigh(1, b.maxy);
    se2->setBounds(bounds);
    ctx->space = se2;
  }

  ctx->si = std::make_shared<ob::SpaceInformation>(ctx->space);
  if (terrain) {
    ctx->terrain = terrain;
    ctx->terrainValidity = std::make_shared<TerrainValidityChecker>(ctx->si, *ctx, *terrain, checker);
    ctx->si->setStateValidityChecker(ctx->terrainValidity);
  } else {
    ctx->validity = std::make_shared<BoxValidityChecker>(ctx->si, *ctx, checker);
    ctx->si->setStateValidityChecker(ctx->validity);
  }
  const double radius = sweepRadius(type, checker.box());
  if (motionCheck == MotionCheck::Auto) {
    motionCheck = checker.name() == "voxel" ? MotionCheck::Fast : MotionCheck::Step;
  }
  // On terrain a state's validity is the terrain checker's (the ground under the footprint, the
  // lifted box): the fast validator's clearance rule does not hold there.
  if (terrain) motionCheck = MotionCheck::Step;
  if (motionCheck == MotionCheck::Fast) {
    ctx->motion =
        std::make_shared<FastMotionValidator>(ctx->si, *ctx, ctx->motionResolution, radius,
                                              config.minTurningRadius, FastMotionValidator::Options{});
  } else {
    ctx->motion = std::make_shared<ResolutionMotionValidator>(ctx->si, *ctx, ctx->motionResolution, radius);
  }
  ctx->si->setMotionValidator(ctx->motion);
  // Planners that count segments themselves (validSegmentCount) see the same resolution.
  const double extent = ctx->space->getMaximumExtent();
  if (extent > 0) ctx->space->setLongestValidSegmentFraction(std::min(1.0, ctx->motionResolution / extent));
  ctx->si->setup();
  return ctx;
}

core::Pose poseOf(const PlanningContext& ctx, const ob::State* state) {
  if (ctx.type == SpaceType::SE3) {
    const auto* s = state->as<ob::SE3StateSpace::StateType>();
    const auto& r = s->rotation();
    const auto rpy = core::rollPitchYaw({r.w, r.x, r.y, r.z});
    return {s->getX(), s->getY(), s->getZ(), rpy[0], rpy[1], rpy[2]};
  }
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  if (ctx.terrain) {
    const GroundPose g = ctx.terrain->place(s->getX(), s->getY(), s->getYaw());
    if (g.verdict != GroundVerdict::NoGround) return g.pose;
  }
  return {s->getX(), s->getY(), ctx.robotZ, 0.0, 0.0, s->getYaw()};
}

void setPose(const PlanningContext& ctx, const core::Pose& pose, ob::State* state) {
  if (ctx.type == SpaceType::SE3) {
    auto* s = state->as<ob::SE3StateSpace::StateType>();
    s->setXYZ(pose.x, pose.y, pose.z);
    const core::QuaternionWxyz q = core::quaternion(pose);
    s->rotation().w = q.w;
    s->rotation().x = q.x;
    s->rotation().y = q.y;
    s->rotation().z = q.z;
    return;
  }
  auto* s = state->as<ob::SE2StateSpace::StateType>();
  s->setXY(pose.x, pose.y);
  s->setYaw(pose.yaw);
}

double metricDistance(const PlanningContext& ctx, const ob::State* a, const ob::State* b) {
  switch (ctx.type) {
    case SpaceType::Dubins:
    case SpaceType::Reeds:
      return ctx.space->distance(a, b);  // the curve length, metres
    case SpaceType::SE2: {
      const auto* sa = a->as<ob::SE2StateSpace::StateType>();
      const auto* sb = b->as<ob::SE2StateSpace::StateType>();
      return std::hypot(sb->getX() - sa->getX(), sb->getY() - sa->getY());
    }
    case SpaceType::SE3: {
      const auto* sa = a->as<ob::SE3StateSpace::StateType>();
      const auto* sb = b->as<ob::SE3StateSpace::StateType>();
      const double dx = sb->getX() - sa->getX(), dy = sb->getY() - sa->getY(), dz = sb->getZ() - sa->getZ();
      return std::sqrt(dx * dx + dy * dy + dz * dz);
    }
  }
  return 0.0;
}

}  // namespace voxbench::planning
