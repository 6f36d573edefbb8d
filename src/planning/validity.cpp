#include "voxbench/planning/validity.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>

#include "voxbench/planning/space.hpp"
#include "voxbench/planning/terrain.hpp"

namespace voxbench::planning {
namespace ob = ompl::base;

BoxValidityChecker::BoxValidityChecker(const ob::SpaceInformationPtr& si, const PlanningContext& ctx,
                                       const collision::CollisionChecker& checker)
    : ob::StateValidityChecker(si), ctx_(ctx), checker_(checker) {}

bool BoxValidityChecker::isValid(const ob::State* state) const {
  if (!si_->satisfiesBounds(state)) return false;
  checks_.add();
  return !checker_.collides(poseOf(ctx_, state));
}

namespace {
// This thread's CPU time (ns): a motion timed on a shared machine does not count the time the
// thread spent preempted (a 1-in-16 sample of wall time would, and one preemption skews its mean).
std::int64_t nowNs() noexcept {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}
}  // namespace

MotionStats CountingMotionValidator::stats() const noexcept {
  MotionStats s;
  s.motions = motions_.total();
  s.checks = checks_.total();
  s.clearances = clearances_.total();
  s.timed = timed_.total();
  s.timedSeconds = static_cast<double>(timedNanos_.total()) * 1e-9;
  return s;
}

CountingMotionValidator::Scope::Scope(const CountingMotionValidator& v) noexcept : v_(v) {
  thread_local unsigned calls = 0;
  if (++calls % kTimedEvery == 0) start_ = nowNs();
}

CountingMotionValidator::Scope::~Scope() {
  if (start_ >= 0) {
    v_.timedNanos_.add(static_cast<std::uint64_t>(std::max<std::int64_t>(0, nowNs() - start_)));
    v_.timed_.add();
  }
  v_.motions_.add();
  if (checks) v_.checks_.add(checks);
  if (clearances) v_.clearances_.add(clearances);
}

ResolutionMotionValidator::ResolutionMotionValidator(const ob::SpaceInformationPtr& si,
                                                     const PlanningContext& ctx, double resolution,
                                                     double boxRadius)
    : CountingMotionValidator(si), ctx_(ctx), resolution_(resolution), boxRadius_(boxRadius) {}

namespace {
// Rotation angle between the orientations of two states (radians).
double rotationAngle(const PlanningContext& ctx, const ob::State* a, const ob::State* b) {
  if (ctx.type == config::SpaceType::SE3) {
    const auto& ra = a->as<ob::SE3StateSpace::StateType>()->rotation();
    const auto& rb = b->as<ob::SE3StateSpace::StateType>()->rotation();
    const double dot = std::min(1.0, std::abs(ra.w * rb.w + ra.x * rb.x + ra.y * rb.y + ra.z * rb.z));
    return 2.0 * std::acos(dot);
  }
  if (ctx.type == config::SpaceType::SE2) {
    double d = std::abs(b->as<ob::SE2StateSpace::StateType>()->getYaw() -
                        a->as<ob::SE2StateSpace::StateType>()->getYaw());
    if (d > M_PI) d = 2.0 * M_PI - d;
    return d;
  }
  return 0.0;  // Dubins/Reeds curves: rotation is bounded by travel / turning radius
}
}  // namespace

unsigned int motionSteps(const PlanningContext& ctx, const ob::State* a, const ob::State* b,
                         double resolution, double boxRadius, double* centreTravel) {
  // Box-centre travel plus the arc swept by the box's far corner when turning in place.
  const double travel = metricDistance(ctx, a, b);
  if (centreTravel != nullptr) *centreTravel = travel;
  double sweep = travel + rotationAngle(ctx, a, b) * boxRadius;
  // On terrain a planar state's centre follows the ground, whose fitted plane under a valid state
  // rises at most max_slope: horizontal steps of resolution * cos(max_slope) are at most
  // `resolution` along such ground (a step between columns, up to max_step, can add more).
  if (ctx.terrain != nullptr && config::isPlanar(ctx.type)) sweep /= std::cos(ctx.terrain->maxSlopeRadians());
  return std::max(1u, static_cast<unsigned int>(std::ceil(sweep / resolution)));
}

unsigned int ResolutionMotionValidator::steps(const ob::State* a, const ob::State* b) const {
  return motionSteps(ctx_, a, b, resolution_, boxRadius_);
}

bool ResolutionMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  Scope scope(*this);
  ++scope.checks;
  if (!si_->isValid(s2)) return false;
  const unsigned int n = steps(s1, s2);
  if (n <= 1) return true;
  ob::State* test = si_->allocState();
  bool ok = true;
  for (unsigned int i = 1; i < n && ok; ++i) {
    si_->getStateSpace()->interpolate(s1, s2, static_cast<double>(i) / n, test);
    ++scope.checks;
    ok = si_->isValid(test);
  }
  si_->freeState(test);
  return ok;
}

bool ResolutionMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                            std::pair<ob::State*, double>& lastValid) const {
  Scope scope(*this);
  const unsigned int n = steps(s1, s2);
  ob::State* test = si_->allocState();
  bool ok = true;
  for (unsigned int i = 1; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    if (i == n) {
      si_->copyState(test, s2);
    } else {
      si_->getStateSpace()->interpolate(s1, s2, t, test);
    }
    ++scope.checks;
    if (!si_->isValid(test)) {
      const double lastT = static_cast<double>(i - 1) / n;
      if (lastValid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, lastT, lastValid.first);
      lastValid.second = lastT;
      ok = false;
      break;
    }
  }
  si_->freeState(test);
  return ok;
}

}  // namespace voxbench::planning
