#pragma once
// voxbench::planning planner registry: the 16 optimizing planners of the paper's Table I, built
// by canonical OMPL name (see config/planner_names.hpp for aliases), with parameters by name.
#include <functional>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>

#include "voxbench/config/config.hpp"
#include "voxbench/core/error.hpp"

namespace voxbench::planning {

/// Builds planner `name` (canonical) on `si`, applies the config's planner_params for it and
/// the config's parallel_instances (CForest, APS: that many RRT* instances). An unknown name,
/// an unknown parameter or a bad value is an Error naming the config key and line.
[[nodiscard]] core::Result<ompl::base::PlannerPtr> makePlanner(const std::string& name,
                                                               const ompl::base::SpaceInformationPtr& si,
                                                               const config::BenchmarkConfig& config);

/// Checks every planner_params entry of `config` against the planners' real parameter sets
/// (builds each planner once on `si`). Returns every problem at once.
[[nodiscard]] core::Status validatePlannerParams(const config::BenchmarkConfig& config,
                                                 const ompl::base::SpaceInformationPtr& si);

/// Gives `planner` voxbench's PlanarNeighbors (src/planning/nearest/planar_neighbors.hpp) in place
/// of OMPL's default nearest-neighbour structure: in Dubins and Reeds-Shepp, for RRT*, Informed
/// RRT*, RRT#, RRTX, LBT-RRT, SST and FMT*. Its answers are NearestNeighborsLinear's (Dubins:
/// nearest() is NearestNeighborsSqrtApprox's, OMPL's default there), from far fewer distance
/// computations. Returns whether it did. makePlanner() calls it, for either checker. Call it
/// before the planner's setup().
bool installPlanarNeighbors(ompl::base::Planner& planner);

/// Puts back the structure OMPL's SelfConfig gives a single-threaded planner (GNAT in a metric
/// space, SqrtApprox otherwise) in the planners installPlanarNeighbors() serves, for comparisons
/// (`voxbench bench neighbors`). Returns whether it did; call it before the planner's setup().
bool installOmplNeighbors(ompl::base::Planner& planner);

/// A factory for an extra planner (e.g. the test-only crash planner), registered by name.
using PlannerFactory = std::function<ompl::base::PlannerPtr(const ompl::base::SpaceInformationPtr&)>;
/// Registers `factory` under `name` and makes the config accept the name. For test builds.
void registerExtraPlanner(const std::string& name, PlannerFactory factory);

}  // namespace voxbench::planning
