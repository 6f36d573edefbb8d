// FastMotionValidator: ResolutionMotionValidator's answers from fewer questions.
//
// The states are those of the reference: state i of n (0 < i < n) interpolated at i / n by the
// space, and state n = s2 itself; a state is valid when it satisfies the space bounds and its box
// does not collide. Clearance skipping (docs/motion_validation.md): the checker's clearance c at a
// centre p means the ball of radius r + c around p (r: the box's bounding-sphere radius) holds no
// occupied cell, so the box at any centre q with |q - p| < c (any rotation) lies inside it and is
// free. Along a motion the centre moves at most centreTravel / n per index step (straight SE2 /
// SE3: linear interpolation; Dubins / Reeds-Shepp: arc length along the curve bounds the chord),
// so the states within reach(c) indices of a queried one are free; their bounds are still tested
// (a box test around p of the same radius, else state by state).
#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>

#include "voxbench/planning/space.hpp"
#include "voxbench/planning/validity.hpp"

namespace voxbench::planning {
namespace ob = ompl::base;
using config::SpaceType;

namespace {
// Margins on every displacement bound: absolute (m) and relative to the centre travel. Both are far
// above the rounding of OMPL's interpolation (~1e-15 relative) and far below a voxel.
constexpr double kMargin = 1e-6;
constexpr double kRelative = 1e-9;
}  // namespace

// One motion being checked: its states, the curve (computed once) and the skip arithmetic.
class FastMotionValidator::Motion {
 public:
  Motion(const FastMotionValidator& v, const ob::State* s1, const ob::State* s2, Scope& scope)
      : v_(v), si_(*v.si_), ctx_(v.ctx_), s1_(s1), s2_(s2), scope_(scope) {
    const SpaceType type = ctx_.type;
    curve_ = type == SpaceType::Dubins || type == SpaceType::Reeds;
    if (curve_) {
      if (type == SpaceType::Dubins) {
        dubins_ = ctx_.space->as<ob::DubinsStateSpace>();
      } else {
        reeds_ = ctx_.space->as<ob::ReedsSheppStateSpace>();
      }
    } else {
      const auto* compound = ctx_.space->as<ob::CompoundStateSpace>();
      rotSpace_ = compound->getSubspace(1).get();
      if (type == SpaceType::SE2) {
        // OMPL's SO2 interpolation between yaws at most pi apart is from + (to - from) * t, which
        // lies between them up to one rounding; with both at least 1e-9 inside [-pi, pi) every
        // interpolated yaw satisfies SO2's bounds (value < pi, value >= -pi).
        const double a = s1->as<ob::SE2StateSpace::StateType>()->getYaw(),
                     b = s2->as<ob::SE2StateSpace::StateType>()->getYaw();
        constexpr double kInside = M_PI - 1e-9;
        yawsInside_ = std::abs(a) <= kInside && std::abs(b) <= kInside && std::abs(b - a) <= M_PI;
      }
    }
    planar_ = type != SpaceType::SE3;
    if (curve_ && v.options_.curveOnce && v.curveLength_) {
      // The curve once for both the step count and the states: the space's distance() is
      // rho * (this curve's length), and its interpolation computes this same curve on its first call.
      double len;
      if (dubins_ != nullptr) {
        dubinsPath_ = dubins_->dubins(s1, s2);
        len = dubinsPath_.length();
      } else {
        reedsPath_ = reeds_->reedsShepp(s1, s2);
        len = reedsPath_.length();
      }
      firstTime_ = false;
      travel_ = v.turningRadius_ * len;
      n_ = std::max(1u, static_cast<unsigned>(std::ceil(travel_ / v.resolution_)));
    } else {
      n_ = motionSteps(ctx_, s1, s2, v.resolution_, v.boxRadius_, &travel_);
    }
  }
  ~Motion() {
    if (scratch_ != nullptr) si_.freeState(scratch_);
    if (boundsScratch_ != nullptr) si_.freeState(boundsScratch_);
    if (rotScratch_ != nullptr) rotSpace_->freeState(rotScratch_);
  }
  Motion(const Motion&) = delete;
  Motion& operator=(const Motion&) = delete;

  [[nodiscard]] unsigned n() const noexcept { return n_; }
  [[nodiscard]] bool curve() const noexcept { return curve_; }

  // Prepares the skip arithmetic: for curves, computes the curve (its length bounds the travel).
  void prepare() {
    if (curve_ && n_ > 1) {
      if (firstTime_) at(1, scratch());  // the first interpolation computes and keeps the curve
      const double len = dubins_ != nullptr ? dubinsPath_.length() : reedsPath_.length();
      if (std::isfinite(len)) {
        travel_ = std::max(travel_, v_.turningRadius_ * len);
      } else {
        skipping_ = false;
      }
    }
    if (!std::isfinite(travel_)) skipping_ = false;
    stepLength_ = travel_ * (1.0 + kRelative) / static_cast<double>(n_);
  }

  // State i (0 < i < n) into `out`, exactly as the reference interpolates it.
  void at(unsigned i, ob::State* out) {
    const double t = static_cast<double>(i) / n_;
    if (curve_ && v_.options_.curveOnce) {
      if (dubins_ != nullptr) {
        dubins_->interpolate(s1_, s2_, t, firstTime_, dubinsPath_, out);
      } else {
        reeds_->interpolate(s1_, s2_, t, firstTime_, reedsPath_, out);
      }
      return;
    }
    if (curve_ && firstTime_) {
      // The curve's length is still wanted for the skip bound (prepare()).
      ob::State* tmp = si_.allocState();
      if (dubins_ != nullptr) {
        dubins_->interpolate(s1_, s2_, t, firstTime_, dubinsPath_, tmp);
      } else {
        reeds_->interpolate(s1_, s2_, t, firstTime_, reedsPath_, tmp);
      }
      si_.freeState(tmp);
    }
    ctx_.space->interpolate(s1_, s2_, t, out);
  }

  [[nodiscard]] ob::State* scratch() {
    if (scratch_ == nullptr) scratch_ = si_.allocState();
    return scratch_;
  }

  // Is `state` valid? Its clearance (0 when not queried or not positive) goes to `c`.
  [[nodiscard]] bool probe(const ob::State* state, double& c) {
    c = 0.0;
    if (!si_.satisfiesBounds(state)) return false;
    const core::Pose pose = poseOf(ctx_, state);
    if (v_.options_.clearance) {
      ++scope_.clearances;
      const double q = clearanceAt(pose);
      if (q > kMargin) {
        c = q;
        return true;
      }
    }
    ++scope_.checks;
    return !ctx_.validity->collides(pose);
  }

  // The clearance of s1 (which the reference never checks; its clearance bounds its neighbours'
  // boxes all the same).
  [[nodiscard]] double startClearance() {
    if (!v_.options_.clearance) return 0.0;
    ++scope_.clearances;
    return clearanceAt(poseOf(ctx_, s1_));
  }

  // The checker's clearance for this space: planar (an upright box at the same height, any yaw:
  // the footprint's circle against the cells in the box's z band) or the bounding sphere's.
  [[nodiscard]] double clearanceAt(const core::Pose& pose) const {
    const collision::CollisionChecker& c = ctx_.validity->checker();
    return planar_ ? c.planarClearance(pose) : c.clearance(pose);
  }

  // The state the reference interpolates at fraction (i - 1) / n for a first invalid state i, into
  // `out` (the lastValid overload's answer).
  void lastValidState(unsigned i, ob::State* out) {
    if (curve_ && !firstTime_ && v_.options_.curveOnce) {
      // OMPL's interpolate copies s1 at t = 0; elsewhere it steps along the same curve.
      if (i == 1) {
        si_.copyState(out, s1_);
      } else {
        at(i - 1, out);
      }
      return;
    }
    ctx_.space->interpolate(s1_, s2_, static_cast<double>(i - 1) / n_, out);
  }

  // Index steps within which the centre stays closer than c to a queried centre.
  [[nodiscard]] unsigned reach(double c) const noexcept {
    if (!skipping_ || !(c > kMargin)) return 0;
    if (stepLength_ <= 0.0) return n_;
    const double m = std::floor((c - kMargin) / stepLength_);
    if (m >= static_cast<double>(n_)) return n_;
    auto k = static_cast<unsigned>(m);
    while (k > 0 && static_cast<double>(k) * stepLength_ + kMargin >= c) --k;
    return k;
  }

  // The first state in [lo, hi] (0 < lo <= hi < n) that violates the bounds, or 0. The states lie
  // within `steps` index steps of `centre` (a state of this motion, or s1; read before any other).
  [[nodiscard]] unsigned firstOutOfBounds(unsigned lo, unsigned hi, const ob::State* centre, unsigned steps) {
    // A straight motion's positions lie on the segment between its ends' (up to a rounding): inside
    // the (convex) bounds where both ends are; else within the skip radius of the queried centre.
    const bool positions = (!curve_ && endsInside()) ||
                           positionsInside(centre, static_cast<double>(steps) * stepLength_ + kMargin);
    // A curve's yaw is normalised by the space (enforceBounds); a straight SE2 motion's stays in its
    // bounds where both yaws lie well inside them (the constructor).
    if (positions && (curve_ || yawsInside_)) return 0;
    if (curve_) return firstOutOnCurve(lo, hi);
    for (unsigned j = lo; j <= hi; ++j) {
      if (positions) {
        if (!rotationInBounds(j)) return j;
      } else {
        if (boundsScratch_ == nullptr) boundsScratch_ = si_.allocState();
        ob::State* s = boundsScratch_;
        at(j, s);
        if (!si_.satisfiesBounds(s)) return j;
      }
    }
    return 0;
  }

 private:
  // firstOutOfBounds() on a curve, where the skip radius around the queried state leaves the
  // bounds: the middle state of [lo, hi] is within max(mid - lo, hi - mid) steps of every state of
  // the range, so a cube of that half side around it inside the bounds clears the whole range;
  // otherwise each half, in order (the first state out is wanted), down to single states.
  [[nodiscard]] unsigned firstOutOnCurve(unsigned lo, unsigned hi) {
    if (boundsScratch_ == nullptr) boundsScratch_ = si_.allocState();
    ob::State* s = boundsScratch_;
    const unsigned mid = lo + (hi - lo) / 2;
    at(mid, s);
    if (positionsInside(s, static_cast<double>(std::max(mid - lo, hi - mid)) * stepLength_ + kMargin))
      return 0;
    const bool midIn = si_.satisfiesBounds(s);  // before the halves reuse the scratch state
    if (mid > lo) {
      if (const unsigned bad = firstOutOnCurve(lo, mid - 1); bad != 0) return bad;
    }
    if (!midIn) return mid;
    return mid < hi ? firstOutOnCurve(mid + 1, hi) : 0;
  }

  // Both ends' positions lie inside the position bounds by the margin (asked once per motion).
  [[nodiscard]] bool endsInside() {
    if (endsInside_ < 0) endsInside_ = positionsInside(s1_, 0.0) && positionsInside(s2_, 0.0) ? 1 : 0;
    return endsInside_ == 1;
  }

  // The cube of half side `radius` around `centre`'s position lies inside the position bounds.
  [[nodiscard]] bool positionsInside(const ob::State* centre, double radius) const {
    double p[3];
    int dims = 2;
    const ob::RealVectorBounds* b;
    if (ctx_.type == SpaceType::SE3) {
      const auto* s = centre->as<ob::SE3StateSpace::StateType>();
      p[0] = s->getX();
      p[1] = s->getY();
      p[2] = s->getZ();
      dims = 3;
      b = &ctx_.space->as<ob::SE3StateSpace>()->getBounds();
    } else {
      const auto* s = centre->as<ob::SE2StateSpace::StateType>();
      p[0] = s->getX();
      p[1] = s->getY();
      b = &ctx_.space->as<ob::SE2StateSpace>()->getBounds();
    }
    for (int d = 0; d < dims; ++d) {
      if (!(p[d] - radius - kMargin >= b->low[d] && p[d] + radius + kMargin <= b->high[d])) return false;
    }
    return true;
  }

  // The rotation of state j (straight SE2 / SE3) satisfies its bounds: the compound space
  // interpolates and bounds each component on its own, so the rotation alone decides.
  [[nodiscard]] bool rotationInBounds(unsigned j) {
    if (rotScratch_ == nullptr) rotScratch_ = rotSpace_->allocState();
    const double t = static_cast<double>(j) / n_;
    rotSpace_->interpolate(s1_->as<ob::CompoundState>()->components[1],
                           s2_->as<ob::CompoundState>()->components[1], t, rotScratch_);
    return rotSpace_->satisfiesBounds(rotScratch_);
  }

  const FastMotionValidator& v_;
  const ob::SpaceInformation& si_;
  const PlanningContext& ctx_;
  const ob::State* s1_;
  const ob::State* s2_;
  Scope& scope_;
  unsigned n_ = 1;
  double travel_ = 0.0;      // bound on the centre's travel from s1 to s2, m
  double stepLength_ = 0.0;  // bound on the centre's travel per index step, m
  bool skipping_ = true;
  bool curve_ = false;
  bool planar_ = false;
  bool yawsInside_ = false;  // SE2: every interpolated yaw satisfies the bounds
  int endsInside_ = -1;      // endsInside(), once known
  const ob::DubinsStateSpace* dubins_ = nullptr;
  const ob::ReedsSheppStateSpace* reeds_ = nullptr;
  bool firstTime_ = true;
  ob::DubinsStateSpace::DubinsPath dubinsPath_;
  ob::ReedsSheppStateSpace::ReedsSheppPath reedsPath_;
  const ob::StateSpace* rotSpace_ = nullptr;
  ob::State* scratch_ = nullptr;
  ob::State* boundsScratch_ = nullptr;  // states tested for their bounds alone
  ob::State* rotScratch_ = nullptr;
};

FastMotionValidator::FastMotionValidator(const ob::SpaceInformationPtr& si, const PlanningContext& ctx,
                                         double resolution, double boxRadius, double turningRadius,
                                         Options options)
    : CountingMotionValidator(si),
      ctx_(ctx),
      resolution_(resolution),
      boxRadius_(boxRadius),
      turningRadius_(turningRadius),
      options_(options) {
  assert(ctx.validity != nullptr && ctx.terrain == nullptr &&
         "the fast validator asks BoxValidityChecker's checker");
  // The checker builds its planar field for a height on the first query there: here, before any
  // planner's clock runs (and, where the parent makes a context, before a trial's process forks).
  if (options.clearance && ctx.type != SpaceType::SE3)
    (void)ctx.validity->checker().planarClearance({0.0, 0.0, ctx.robotZ, 0.0, 0.0, 0.0});
  // The step count may come from the curve the validator computes anyway when the space's distance()
  // is turningRadius * that curve's length, bit for bit: an asymmetric Dubins space (a symmetric one
  // takes the shorter of two curves) or Reeds-Shepp, built with this turning radius.
  const bool dubins = ctx.type == SpaceType::Dubins, reeds = ctx.type == SpaceType::Reeds;
  if ((dubins && !ctx.space->hasSymmetricDistance()) || reeds) {
    ob::State* a = si_->allocState();
    ob::State* b = si_->allocState();
    bool same = true;
    const double probes[][6] = {{0, 0, 0, 3, 1, 2}, {1, -2, 0.5, -4, 2, -2.5}, {0.2, 0.1, 3, 0.3, -0.1, -3}};
    for (const auto& p : probes) {
      auto* sa = a->as<ob::SE2StateSpace::StateType>();
      auto* sb = b->as<ob::SE2StateSpace::StateType>();
      sa->setXY(p[0], p[1]);
      sa->setYaw(p[2]);
      sb->setXY(p[3], p[4]);
      sb->setYaw(p[5]);
      const double len = dubins ? ctx.space->as<ob::DubinsStateSpace>()->dubins(a, b).length()
                                : ctx.space->as<ob::ReedsSheppStateSpace>()->reedsShepp(a, b).length();
      same = same && ctx.space->distance(a, b) == turningRadius * len;
    }
    si_->freeState(a);
    si_->freeState(b);
    curveLength_ = same;
  }
}

bool FastMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  Scope scope(*this);
  Motion m(*this, s1, s2, scope);
  double c2 = 0.0;
  if (!m.probe(s2, c2)) return false;  // the end state first, as the reference
  const unsigned n = m.n();
  if (n <= 1) return true;
  m.prepare();
  unsigned lo = 1, hi = n - 1;
  // The start's clearance frees the first states; the end's the last (straight motions only: a
  // curve's end may lie a rounding error away from s2).
  if (const unsigned k = std::min(m.reach(m.startClearance()), hi); k > 0) {
    if (m.firstOutOfBounds(1, k, s1, k) != 0) return false;
    lo = k + 1;
  }
  if (!m.curve() && lo <= hi) {
    if (const unsigned k = m.reach(c2); k > 0) {
      const unsigned from = k >= n - lo ? lo : n - k;
      if (m.firstOutOfBounds(from, hi, s2, n - from) != 0) return false;
      hi = from - 1;
    }
  }
  if (lo > hi) return true;
  ob::State* test = m.scratch();
  if (!options_.bisect) {
    for (unsigned i = lo; i <= hi;) {
      m.at(i, test);
      double c = 0.0;
      if (!m.probe(test, c)) return false;
      const unsigned end = std::min(hi, i + m.reach(c));
      if (end > i && m.firstOutOfBounds(i + 1, end, test, end - i) != 0) return false;
      i = end + 1;
    }
    return true;
  }
  // Bisection, breadth first (OMPL's DiscreteMotionValidator order): a colliding motion is found
  // after few checks. Each queried state frees its reach on both sides.
  thread_local std::vector<std::pair<unsigned, unsigned>> queue;
  queue.clear();
  queue.emplace_back(lo, hi);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const auto [a, b] = queue[head];
    const unsigned mid = a + (b - a) / 2;
    m.at(mid, test);
    double c = 0.0;
    if (!m.probe(test, c)) return false;
    const unsigned k = m.reach(c);
    const unsigned ra = mid - std::min(k, mid - a), rb = mid + std::min(k, b - mid);
    if (ra < mid && m.firstOutOfBounds(ra, mid - 1, test, mid - ra) != 0) return false;
    if (rb > mid && m.firstOutOfBounds(mid + 1, rb, test, rb - mid) != 0) return false;
    if (ra > a) queue.emplace_back(a, ra - 1);
    if (rb < b) queue.emplace_back(rb + 1, b);
  }
  return true;
}

bool FastMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                      std::pair<ob::State*, double>& lastValid) const {
  Scope scope(*this);
  Motion m(*this, s1, s2, scope);
  const unsigned n = m.n();
  // The reference's answer when state i (1..n) is the first invalid one.
  auto invalidAt = [&](unsigned i) {
    const double lastT = static_cast<double>(i - 1) / n;
    if (lastValid.first != nullptr) m.lastValidState(i, lastValid.first);
    lastValid.second = lastT;
    return false;
  };
  m.prepare();
  // In order: the first invalid state is wanted. Each valid state frees its reach ahead.
  unsigned i = 1;
  if (n > 1) {
    if (const unsigned k = std::min(m.reach(m.startClearance()), n - 1); k > 0) {
      if (const unsigned bad = m.firstOutOfBounds(1, k, s1, k); bad != 0) return invalidAt(bad);
      i = k + 1;
    }
  }
  ob::State* test = m.scratch();
  while (i <= n) {
    const ob::State* state = s2;
    if (i < n) {
      m.at(i, test);
      state = test;
    }
    double c = 0.0;
    if (!m.probe(state, c)) return invalidAt(i);
    if (i == n) break;
    const unsigned end = std::min(n - 1, i + m.reach(c));
    if (end > i) {
      if (const unsigned bad = m.firstOutOfBounds(i + 1, end, test, end - i); bad != 0) return invalidAt(bad);
    }
    i = end + 1;
  }
  return true;
}

}  // namespace voxbench::planning
