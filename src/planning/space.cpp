#include "voxbench/planning/space.hpp"

#include <cmath>

#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>

#include "voxbench/planning/terrain.hpp"
#include "voxbench/planning/validity.hpp"

namespace voxbench::planning {
namespace ob = ompl::base;
using config::SpaceType;

std::uint64_t PlanningContext::checks() const noexcept {
  return (validity ? validity->checks() : 0) + (terrainValidity ? terrainValidity->checks() : 0);
}

std::unique_ptr<PlanningContext> makeContext(SpaceType type, const config::BenchmarkConfig& config,
                                             const collision::CollisionChecker& checker, double mapResolution,
                                             const TerrainModel* terrain) {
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
      se2 = std::make_shared<ob::DubinsStateSpace>(config.minTurningRadius);
    } else if (type == SpaceType::Reeds) {
      se2 = std::make_shared<ob::ReedsSheppStateSpace>(config.minTurningRadius);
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
  const core::BoxSize box = checker.box();
  const double radius = type == SpaceType::SE3
                            ? 0.5 * std::sqrt(box.x * box.x + box.y * box.y + box.z * box.z)
                            : 0.5 * std::hypot(box.x, box.y);
  ctx->si->setMotionValidator(
      std::make_shared<ResolutionMotionValidator>(ctx->si, *ctx, ctx->motionResolution, radius));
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
