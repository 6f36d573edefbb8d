#pragma once
// voxbench::bench ground truth: each problem's reference path, found by the config's
// `ground_truth.method` (config::GroundTruthMethod). The experiment runs it in an isolated child
// like any trial; its metric length is what every normalized length divides by.
#include <vector>

#include "voxbench/bench/records.hpp"
#include "voxbench/bench/trial.hpp"

namespace voxbench::bench {

/// Runs the ground-truth search `*spec.groundTruth` on spec's problem in this process:
/// - `planner`: runTrial(spec), one run of spec.planner for spec.timeLimit (today's records exactly);
/// - `shortcut`: `runs` runs of spec.planner, each on 9/10 of timeLimit / runs, each exact path then
///   shortcut (OMPL's PathSimplifier: reduceVertices, shortcutPath, collapseCloseVertices, until it
///   stops improving or the run's share is spent); the path with the fewest metres is kept.
/// Every kept path is checked again, state by state and motion by motion, through the context's
/// validity checker and motion validator; a shortcut that fails the check is dropped for the
/// planner's own path. Random choices come from OMPL's RNG: seed it first (seedOmpl()).
[[nodiscard]] RunRecord runGroundTruth(const TrialSpec& spec);

/// True when `path` (box-centre poses, as stored) is valid on spec's space: every state passes
/// the validity checker and every consecutive pair the motion validator of the context that
/// spec's config builds (its checker, motion_check_resolution, terrain model).
[[nodiscard]] bool validPath(const TrialSpec& spec, const std::vector<core::Pose>& path);

/// The share of a shortcut run's time its planner gets (the rest bounds the shortcutting).
inline constexpr double kShortcutPlanShare = 0.9;

}  // namespace voxbench::bench
