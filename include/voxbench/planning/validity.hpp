#pragma once
// voxbench::planning validity and motion checking. Kept apart, as in OMPL: the validity checker
// answers for one state; the motion validator checks an edge every `resolution` metres.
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

  /// Collision checks made through this checker (states outside the bounds cost none).
  [[nodiscard]] std::uint64_t checks() const noexcept { return checks_.total(); }

 private:
  const PlanningContext& ctx_;
  const collision::CollisionChecker& checker_;
  mutable core::ShardedCounter checks_;
};

/// Checks a motion at states at most `resolution` metres apart along it (box-centre travel, plus
/// the sweep of the box's far corner for rotation), and stops at the first invalid one.
/// OMPL's default validator spaces checks by a fraction of the space's extent (often metres),
/// which skips thin obstacles. Thread-safe.
class ResolutionMotionValidator final : public ompl::base::MotionValidator {
 public:
  ResolutionMotionValidator(const ompl::base::SpaceInformationPtr& si, const PlanningContext& ctx,
                            double resolution, double boxRadius);

  [[nodiscard]] bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  [[nodiscard]] bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                                 std::pair<ompl::base::State*, double>& lastValid) const override;

  /// Number of intermediate steps the motion a -> b is checked at (>= 1; includes b).
  [[nodiscard]] unsigned int steps(const ompl::base::State* a, const ompl::base::State* b) const;

 private:
  const PlanningContext& ctx_;
  double resolution_;
  double boxRadius_;
};

}  // namespace voxbench::planning
