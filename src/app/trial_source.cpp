// The results database read as plain ui::TrialData: the adapter between the benchmark's store and
// the render side (`replay`, `scene`, `figures`).
#include "trial_source.hpp"

#include <algorithm>

#include "voxbench/bench/store.hpp"
#include "voxbench/config/config.hpp"

namespace voxbench::app {

core::Result<TrialSource> loadTrialData(const std::filesystem::path& dbPath,
                                        const std::filesystem::path& mapOverride) {
  auto store = bench::ResultStore::openReadOnly(dbPath);
  if (!store) return store.error();
  TrialSource src;
  ui::TrialData& d = src.data;
  d.title = dbPath.filename().string();
  auto experiments = store->experiments();
  if (!experiments) return experiments.error();
  for (const auto& e : *experiments) {
    d.spaces.push_back(e.name);
    src.timeLimits[e.name] = e.timeLimit;
  }
  auto planners = store->planners();
  if (!planners) return planners.error();
  for (const auto& p : *planners) {
    if (std::find(d.planners.begin(), d.planners.end(), p.name) == d.planners.end())
      d.planners.push_back(p.name);
  }
  auto problems = store->problems();
  if (!problems) return problems.error();
  for (const auto& p : *problems) {
    d.problems.push_back({p.space, p.index, p.start, p.goal, p.gtPath});
    src.groundTruthCost[{p.space, p.index}] = p.gtLength;
    ProblemReference& ref = src.references[{p.space, p.index}];
    ref.groundTruthMetres = p.gtMetricLength;
    ref.degraded = p.gtDegraded;
  }
  auto bounds = store->bounds();
  if (!bounds) return bounds.error();
  for (const auto& b : *bounds) src.references[{b.space, b.index}].bounds = b;
  auto runs = store->runs();
  if (!runs) return runs.error();
  src.runs.reserve(runs->size());
  for (auto& r : *runs) {
    const bench::RunRecord& rec = r.record;
    d.runs.push_back({rec.planner, rec.space, rec.problemIndex, rec.runIndex, static_cast<int>(rec.status),
                      rec.exact, rec.solved ? rec.metricLength : 0.0,
                      rec.interpolatedPath.empty() ? rec.path : rec.interpolatedPath});
    src.runs.push_back(std::move(r.record));
  }
  // The map: --map, else vb_meta.map (relative paths against the database's folder).
  std::filesystem::path map = mapOverride;
  if (map.empty()) {
    auto meta = store->meta("map");
    if (!meta) return meta.error();
    if (!meta->has_value())
      return core::Error{dbPath.string() + ": vb_meta has no 'map' entry; pass --map FILE"};
    map = **meta;
    if (map.is_relative()) map = dbPath.parent_path() / map;
    if (!std::filesystem::exists(map)) {
      return core::Error{dbPath.string() + ": its map " + map.string() + " does not exist; pass --map FILE"};
    }
  }
  src.mapPath = map;
  // The robot box from the stored configuration (default box when it cannot be read).
  auto yaml = store->meta("config_yaml");
  if (yaml && yaml->has_value()) {
    auto cfg = config::parseConfig(**yaml, dbPath.string() + ":vb_meta.config_yaml", dbPath.parent_path(),
                                   {.requireFiles = false});
    if (cfg) d.box = cfg->robotBody;
  }
  return src;
}

}  // namespace voxbench::app
