#pragma once
// voxbench::app planning world: what the commands that plan outside `run` (rerun, bench bounds,
// bench ground-truth) build from a config — the map, the collision checker over it, and the
// terrain model when `ground_model: terrain`.
#include <memory>

#include "voxbench/collision/checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/core/error.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/planning/terrain.hpp"

namespace voxbench::app {

/// The checker refers to `map`: the world stays where it was made (hence the unique_ptr).
struct PlanningWorld {
  env::Map map;
  std::unique_ptr<collision::CollisionChecker> checker;
  std::unique_ptr<planning::TerrainModel> terrain;  // null for fixed_z
};

/// Loads cfg.octomapFile with `load` (its updateInnerOccupancy comes from the config) and builds
/// the checker and terrain; the first error stops it.
[[nodiscard]] core::Result<std::unique_ptr<PlanningWorld>> loadPlanningWorld(
    const config::BenchmarkConfig& cfg, env::LoadOptions load = {});

}  // namespace voxbench::app
