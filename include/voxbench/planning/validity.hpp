#pragma once
// voxbench::planning validity and motion checking. Kept apart, as in OMPL: the validity checker
// answers for one state; the motion validator checks an edge every `resolution` metres.
//
// Index:
//   BoxValidityChecker        - bounds + the collision checker, for one state.
//   MotionStats               - what a motion validator did: motions, checks, time per motion.
//   CountingMotionValidator   - the base of both validators (counts what they do).
//   ResolutionMotionValidator - the reference: every state at the resolution, in order.
//   FastMotionValidator       - the same answers (both overloads, lastValid included) from fewer
//                               checks: end state first, bisection, clearance skipping, the
//                               Dubins / Reeds-Shepp curve computed once (docs/motion_validation.md).
//   motionSteps()             - the states a motion is checked at (shared by both).
#include <atomic>
#include <cstdint>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>

#include "voxbench/collision/checker.hpp"
#include "voxbench/core/counter.hpp"

namespace voxbench::planning {

struct PlanningContext;

/// A state is valid when it lies within the space bounds and the box does not collide.
/// Thread-safe (the checker is; the counter is per thread).
class BoxValidityChecker final : public ompl::base::StateValidityChecker {
 public:
  /// `ctx` and `checker` are borrowed and must outlive this object.
  BoxValidityChecker(const ompl::base::SpaceInformationPtr& si, const PlanningContext& ctx,
                     const collision::CollisionChecker& checker);

  [[nodiscard]] bool isValid(const ompl::base::State* state) const override;

  /// The collision checker's answer for the box at `pose` (no bounds test). Counts one check.
  [[nodiscard]] bool collides(const core::Pose& pose) const {
    checks_.add();
    return checker_.collides(pose);
  }
  [[nodiscard]] const collision::CollisionChecker& checker() const noexcept { return checker_; }

  /// Collision checks made through this checker (states outside the bounds cost none).
  [[nodiscard]] std::uint64_t checks() const noexcept { return checks_.total(); }

 private:
  const PlanningContext& ctx_;
  const collision::CollisionChecker& checker_;
  mutable core::ShardedCounter checks_;
};

/// What a motion validator did, summed over threads. Time is the thread's CPU time, sampled (one
/// motion in kTimedEvery per thread is timed), so that the clock costs the planner nothing
/// measurable and preemption on a shared machine does not count.
struct MotionStats {
  std::uint64_t motions = 0;     // checkMotion() calls, both overloads
  std::uint64_t checks = 0;      // collision checks made for them
  std::uint64_t clearances = 0;  // clearance queries made for them
  std::uint64_t timed = 0;       // motions timed
  double timedSeconds = 0.0;     // their summed time
  [[nodiscard]] double checksPerMotion() const noexcept {
    return motions ? static_cast<double>(checks) / static_cast<double>(motions) : 0.0;
  }
  [[nodiscard]] double secondsPerMotion() const noexcept {
    return timed ? timedSeconds / static_cast<double>(timed) : 0.0;
  }
};

/// The number of states the motion a -> b is checked at (>= 1; includes b): box-centre travel
/// (metricDistance()) plus the arc swept by the box's far corner for rotation, over `resolution`.
/// `centreTravel`, when given, receives metricDistance().
[[nodiscard]] unsigned int motionSteps(const PlanningContext& ctx, const ompl::base::State* a,
                                       const ompl::base::State* b, double resolution, double boxRadius,
                                       double* centreTravel = nullptr);

/// A motion validator that counts its motions, checks and (sampled) time. Thread-safe.
class CountingMotionValidator : public ompl::base::MotionValidator {
 public:
  static constexpr unsigned kTimedEvery = 16;
  using ompl::base::MotionValidator::MotionValidator;
  [[nodiscard]] MotionStats stats() const noexcept;

 protected:
  // Counts one motion for its lifetime; times it if it is this thread's kTimedEvery-th.
  class Scope {
   public:
    explicit Scope(const CountingMotionValidator& v) noexcept;
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;
    std::uint64_t checks = 0, clearances = 0;

   private:
    const CountingMotionValidator& v_;
    std::int64_t start_ = -1;  // steady-clock ns, or -1 when not timed
  };

 private:
  mutable core::ShardedCounter motions_, checks_, clearances_, timed_, timedNanos_;
};

/// Checks a motion at motionSteps() states evenly spaced along it, in order, and stops at the
/// first invalid one. The reference (`collision_checker: fcl`). Thread-safe.
/// OMPL's default validator spaces checks by a fraction of the space's extent (often metres),
/// which skips thin obstacles.
class ResolutionMotionValidator final : public CountingMotionValidator {
 public:
  ResolutionMotionValidator(const ompl::base::SpaceInformationPtr& si, const PlanningContext& ctx,
                            double resolution, double boxRadius);

  [[nodiscard]] bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  /// On an invalid motion, `lastValid.second` = (i - 1) / n for the first invalid state i of n, and
  /// `lastValid.first` (when not null) the state interpolated there; untouched on a valid one.
  [[nodiscard]] bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                                 std::pair<ompl::base::State*, double>& lastValid) const override;

  /// Number of intermediate steps the motion a -> b is checked at (>= 1; includes b).
  [[nodiscard]] unsigned int steps(const ompl::base::State* a, const ompl::base::State* b) const;

 private:
  const PlanningContext& ctx_;
  double resolution_;
  double boxRadius_;
};

/// The answers of ResolutionMotionValidator (the same states, bounds included; on the lastValid
/// overload the same first invalid state, fraction and interpolated state) from fewer questions:
///  - the end state first, then bisection (the bool overload; lastValid needs the first invalid
///    state in order, so that overload sweeps from the start);
///  - clearance skipping: a state whose box-centre lies within the checker's clearance() of an
///    already queried centre is free without a check (docs/motion_validation.md has the rule);
///  - Dubins and Reeds-Shepp curves computed once per motion (OMPL's interpolate overload that
///    keeps the path) instead of once per state.
/// Used with `collision_checker: voxel`. Thread-safe.
class FastMotionValidator final : public CountingMotionValidator {
 public:
  struct Options {
    bool clearance = true;  // skip states from clearance() (off: every state is checked)
    bool bisect = true;     // bool overload: end state, then bisection (off: in order)
    bool curveOnce = true;  // DUBINS / REEDS: one curve per motion (off: OMPL's interpolate per state)
  };
  /// `turningRadius`: the DUBINS / REEDS space's (unused otherwise).
  FastMotionValidator(const ompl::base::SpaceInformationPtr& si, const PlanningContext& ctx,
                      double resolution, double boxRadius, double turningRadius, Options options);

  [[nodiscard]] bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  [[nodiscard]] bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                                 std::pair<ompl::base::State*, double>& lastValid) const override;

  [[nodiscard]] const Options& options() const noexcept { return options_; }

 private:
  class Motion;
  const PlanningContext& ctx_;
  double resolution_;
  double boxRadius_;
  double turningRadius_;
  Options options_;
  bool curveLength_ = false;  // DUBINS / REEDS: the step count from the motion's own curve
};

}  // namespace voxbench::planning
