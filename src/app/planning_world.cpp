#include "planning_world.hpp"

#include <utility>

namespace voxbench::app {

core::Result<std::unique_ptr<PlanningWorld>> loadPlanningWorld(const config::BenchmarkConfig& cfg,
                                                               env::LoadOptions load) {
  load.updateInnerOccupancy = cfg.repairInnerNodes;
  auto map = env::loadMap(cfg.octomapFile, load);
  if (!map) return map.error();
  auto world = std::make_unique<PlanningWorld>(PlanningWorld{std::move(map.value()), nullptr, nullptr});
  auto checker = collision::makeChecker(cfg.collisionChecker, world->map, cfg.robotBody);
  if (!checker) return checker.error();
  world->checker = std::move(checker.value());
  if (cfg.groundModel == config::GroundModel::Terrain) {
    auto terrain = planning::makeTerrain(world->map, cfg);
    if (!terrain) return terrain.error();
    world->terrain = std::move(terrain.value());
  }
  return world;
}

}  // namespace voxbench::app
