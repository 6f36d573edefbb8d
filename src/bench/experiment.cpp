#include "voxbench/bench/experiment.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <map>
#include <sstream>

#include <ompl/util/Console.h>
#include <nlohmann/json.hpp>

#include "experiment_internal.hpp"
#include "voxbench/bench/ground_truth.hpp"
#include "voxbench/bench/isolate.hpp"
#include "voxbench/bench/trial.hpp"
#include "voxbench/core/progress.hpp"
#include "voxbench/core/seed.hpp"
#include "voxbench/planning/planners.hpp"
#include "voxbench/planning/space.hpp"
#include "voxbench/planning/terrain.hpp"

namespace voxbench::bench {
using config::SpaceType;
using core::Error;
using core::Result;
using core::Status;

namespace {

bool inBounds(const config::Bounds& b, const core::Pose& p, bool planar) {
  return p.x >= b.minx && p.x <= b.maxx && p.y >= b.miny && p.y <= b.maxy &&
         (planar || (p.z >= b.minz && p.z <= b.maxz));
}

core::Result<core::Pose> samplePose(const config::BenchmarkConfig& config,
                                    const collision::CollisionChecker& checker, SpaceType space,
                                    std::mt19937_64& rng, const char* which, const core::Pose* awayFrom,
                                    const planning::TerrainModel* terrain) {
  const config::Bounds& b = config.bounds;
  std::uniform_real_distribution<double> ux(b.minx, b.maxx), uy(b.miny, b.maxy), uz(b.minz, b.maxz),
      uyaw(b.minyaw, b.maxyaw);
  const bool planar = config::isPlanar(space);
  int valid = 0;
  for (int i = 0; i < config.maxSampleAttempts; ++i) {
    core::Pose p;
    p.x = ux(rng);
    p.y = uy(rng);
    p.z = planar ? config.robotZ : uz(rng);
    p.yaw = uyaw(rng);
    if (terrain && planar) {
      const planning::GroundPose g = terrain->place(p.x, p.y, p.yaw);
      if (!inBounds(b, p, planar) || g.verdict != planning::GroundVerdict::Ok || checker.collides(g.pose))
        continue;
      p = g.pose;
    } else if (terrain) {
      const auto ground = terrain->elevation().heightAt(p.x, p.y);
      if (!ground) continue;
      p.z = *ground + config.robotBody.z / 2 +
            std::uniform_real_distribution<double>(0.0, config.terrain.groundBand)(rng);
      if (!inBounds(b, p, planar) || terrain->judge(p) != planning::GroundVerdict::Ok || checker.collides(p))
        continue;
    } else if (!inBounds(b, p, planar) || checker.collides(p)) {
      continue;
    }
    ++valid;
    if (awayFrom) {
      const double d =
          std::sqrt((p.x - awayFrom->x) * (p.x - awayFrom->x) + (p.y - awayFrom->y) * (p.y - awayFrom->y) +
                    (p.z - awayFrom->z) * (p.z - awayFrom->z));
      if (d < config.minStartGoalDistance) continue;
    }
    return p;
  }
  std::ostringstream why;
  why << "no valid " << which << " found in " << config.maxSampleAttempts << " samples";
  if (valid == 0) {
    why << ": every sample collided; the bounds may lie inside obstacles"
        << (terrain ? " or the ground may be too steep, stepped or missing there (terrain:)"
                    : (planar ? " or robot_z may put the box into the ground" : ""));
  } else {
    why << ": " << valid << " were collision-free but none was at least " << config.minStartGoalDistance
        << " m (min_euclidean_dist_start_to_goal) from the start";
  }
  return Error{why.str()};
}

std::string failureKey(const RunRecord& r) {
  if (r.status == RunStatus::Abort) return "hung (killed at the time limit)";
  if (r.status == RunStatus::OutOfMemory) return "out of memory";
  return r.failure.empty() ? "crash" : r.failure;
}

}  // namespace

void tally(PlannerSummary& s, const RunRecord& r) {
  ++s.runs;
  switch (r.status) {
    case RunStatus::ExactSolution:
      ++s.exact;
      break;
    case RunStatus::ApproximateSolution:
      ++s.approximate;
      break;
    case RunStatus::Crash:
      ++s.crash;
      ++s.failures[failureKey(r)];
      break;
    case RunStatus::Abort:
      ++s.abort;
      ++s.failures[failureKey(r)];
      break;
    case RunStatus::OutOfMemory:
      ++s.outOfMemory;
      ++s.failures[failureKey(r)];
      break;
    default:
      ++s.none;
      break;
  }
}

// The work of a trial in its child: a fresh process seeds OMPL first.
std::function<std::string()> trialWork(const TrialSpec& spec) {
  const bool fresh = spec.config->isolation == config::Isolation::Process;
  return [&spec, fresh] {
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    if (fresh) seedOmpl(spec.seed);
    return toJson(spec.groundTruth ? runGroundTruth(spec) : runTrial(spec));
  };
}

RunRecord recordFromOutcome(const TrialSpec& spec, ChildOutcome out) {
  const config::BenchmarkConfig& config = *spec.config;
  const bool fresh = config.isolation == config::Isolation::Process;
  if (out.kind == ChildOutcome::Kind::Ok) {
    auto rec = runFromJson(out.payload);
    if (rec) {
      if (fresh) rec->wallTime = out.wallSeconds;
      rec->stderrText = std::move(out.stderrText);
      return std::move(rec.value());
    }
    out.kind = ChildOutcome::Kind::Error;
    out.message = rec.error().message;
  }
  RunRecord rec = emptyRecord(spec);
  rec.time = std::min(out.wallSeconds, spec.timeLimit + config.killGrace);
  rec.wallTime = out.wallSeconds;
  rec.memoryMb = out.usedMb;
  switch (out.kind) {
    case ChildOutcome::Kind::Crash:
      rec.status = RunStatus::Crash;
      break;
    case ChildOutcome::Kind::Timeout:
      rec.status = RunStatus::Abort;
      break;
    case ChildOutcome::Kind::OutOfMemory:
      rec.status = RunStatus::OutOfMemory;
      break;
    default:
      rec.status = RunStatus::Crash;
      break;  // an exception: OMPL's Benchmark calls this Crash
  }
  rec.failure = out.message;
  rec.stderrText = std::move(out.stderrText);
  return rec;
}

ChildLimits trialLimits(const TrialSpec& spec) {
  ChildLimits limits;
  limits.wallSeconds = spec.timeLimit + spec.config->killGrace;
  limits.memoryMb = spec.config->maxMemoryMb;
  return limits;
}

// One planner run, isolated; a failed child becomes a record with the matching status.
RunRecord executeTrial(const TrialSpec& spec) {
  const config::BenchmarkConfig& config = *spec.config;
  const auto work = trialWork(spec);
  ChildOutcome out =
      config.isolation == config::Isolation::None ? runInProcess(work) : runInChild(work, trialLimits(spec));
  return recordFromOutcome(spec, std::move(out));
}

std::uint64_t problemSeed(const config::BenchmarkConfig& config, SpaceType space, int index) {
  return core::deriveSeed(config.seed, {core::hashName(std::string(config::spaceName(space)).c_str()),
                                        static_cast<std::uint64_t>(index)}) &
         kSeedMask;
}

std::uint64_t runSeed(const config::BenchmarkConfig& config, SpaceType space, int index,
                      const std::string& planner, int run) {
  return core::deriveSeed(problemSeed(config, space, index),
                          {core::hashName(planner.c_str()), static_cast<std::uint64_t>(run)}) &
         kSeedMask;
}

core::Result<std::pair<core::Pose, core::Pose>> sampleCandidate(const config::BenchmarkConfig& config,
                                                                const collision::CollisionChecker& checker,
                                                                SpaceType space, std::mt19937_64& rng,
                                                                const planning::TerrainModel* terrain) {
  auto start = samplePose(config, checker, space, rng, "start", nullptr, terrain);
  if (!start) return start.error();
  auto goal = samplePose(config, checker, space, rng, "goal", &start.value(), terrain);
  if (!goal) return goal.error();
  return std::make_pair(start.value(), goal.value());
}

core::Status checkBoundsAgainstMap(const config::BenchmarkConfig& config, const env::Map& map) {
  if (config.allowOutsideMap) return {};
  const core::Aabb& m = map.bounds();
  const config::Bounds& b = config.bounds;
  auto range = [](double lo, double hi) {
    std::ostringstream o;
    o << "[" << lo << ", " << hi << "]";
    return o.str();
  };
  const std::string extent = "the map's extent is x " + range(m.min.x, m.max.x) + ", y " +
                             range(m.min.y, m.max.y) + ", z " + range(m.min.z, m.max.z) + " (" +
                             map.source().string() + ")";
  const std::string file = config.sourceFile.empty() ? std::string("<config>") : config.sourceFile.string();
  const std::string fix = "; set allow_outside_map: true to plan there anyway";
  if (b.maxx < m.min.x || b.minx > m.max.x || b.maxy < m.min.y || b.miny > m.max.y) {
    return Error{file + ": state_space_bounds x " + range(b.minx, b.maxx) + ", y " + range(b.miny, b.maxy) +
                 " lie entirely outside the map: " + extent + fix};
  }
  bool planar = false, spatial = false;
  for (SpaceType s : config.stateSpaces) (config::isPlanar(s) ? planar : spatial) = true;
  // With ground_model: terrain the box stands on the ground, and robot_z is not used.
  const bool fixedZ = config.groundModel == config::GroundModel::FixedZ;
  if (planar && fixedZ && (config.robotZ < m.min.z || config.robotZ > m.max.z)) {
    std::ostringstream z;
    z << config.robotZ;
    return Error{file + ": robot_z " + z.str() + " is " + (config.robotZ < m.min.z ? "below" : "above") +
                 " the map: " + extent + fix};
  }
  if (spatial && (b.maxz < m.min.z || b.minz > m.max.z)) {
    return Error{file + ": state_space_bounds z " + range(b.minz, b.maxz) +
                 " lie entirely outside the map: " + extent + fix};
  }
  return {};
}

core::Result<PlannerSettings> resolvePlannerSettings(const config::BenchmarkConfig& config,
                                                     const env::Map& map,
                                                     const collision::CollisionChecker& checker) {
  auto work = [&] {
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    nlohmann::json out = nlohmann::json::object();
    nlohmann::json errors = nlohmann::json::array();
    auto ctx = planning::makeContext(config.stateSpaces.front(), config, checker, map.resolution());
    if (auto s = planning::validatePlannerParams(config, ctx->si); !s) {
      for (const auto& d : s.error().details) errors.push_back(d);
    }
    // The problem-making planners' own parameters, named by their keys.
    for (const auto& [key, maker] :
         {std::pair<std::string, const config::PlannerTime*>{"solvability_check", &config.solvability},
          {"ground_truth", &config.groundTruth}}) {
      if (maker->params.empty()) continue;
      config::BenchmarkConfig own = config;
      own.plannerParams = {{maker->planner, maker->params}};
      if (auto s = planning::validatePlannerParams(own, ctx->si); !s) {
        const std::string from = ": planner_params." + maker->planner + ".";
        for (std::string d : s.error().details) {
          if (auto at = d.find(from); at != std::string::npos)
            d.replace(at, from.size(), ": " + key + ".params.");
          errors.push_back(d);
        }
      }
    }
    for (const std::string& name : config.selectedPlanners) {
      auto planner = planning::makePlanner(name, ctx->si, config);
      if (!planner) continue;  // reported by validatePlannerParams
      std::map<std::string, std::string> params;
      planner.value()->params().getParams(params);
      nlohmann::json p = nlohmann::json::array();
      for (const auto& [k, v] : params) p.push_back({k, v});
      out[name] = p;
    }
    return nlohmann::json{{"settings", out}, {"errors", errors}}.dump();
  };
  ChildOutcome o =
      config.isolation == config::Isolation::None ? runInProcess(work) : runInChild(work, {60.0, 0.0});
  if (o.kind != ChildOutcome::Kind::Ok) return Error{"cannot construct the planners: " + o.message};
  const auto j = nlohmann::json::parse(o.payload);
  if (!j.at("errors").empty()) {
    Error e{(config.sourceFile.empty() ? std::string("<config>") : config.sourceFile.string()) + ": " +
            std::to_string(j.at("errors").size()) + " error(s) in planner_params"};
    for (const auto& d : j.at("errors")) e.details.push_back(d.get<std::string>());
    return e;
  }
  PlannerSettings out;
  for (const auto& [name, params] : j.at("settings").items()) {
    for (const auto& kv : params)
      out[name].emplace_back(kv.at(0).get<std::string>(), kv.at(1).get<std::string>());
  }
  return out;
}

std::string problemSetYaml(const config::BenchmarkConfig& config) {
  config::BenchmarkConfig c = config;
  c.selectedPlanners.clear();
  c.plannerTimeout = 0;
  c.batchSize = 0;
  c.resultsOutputFile.clear();
  c.sourceFile.clear();
  return config::toYaml(c);
}

std::string benchmarkYaml(const config::BenchmarkConfig& config) {
  config::BenchmarkConfig c = config;
  c.resultsOutputFile.clear();
  c.sourceFile.clear();
  return config::toYaml(c);
}

std::vector<TrialKey> allTrials(const config::BenchmarkConfig& config) {
  std::vector<TrialKey> out;
  for (SpaceType space : config.stateSpaces) {
    for (int pi = 0; pi < config.epochs; ++pi) {
      for (int ri = 0; ri < config.batchSize; ++ri) {
        for (const std::string& planner : config.selectedPlanners) out.push_back({space, pi, ri, planner});
      }
    }
  }
  return out;
}

int trialSlots(const config::BenchmarkConfig& config, const std::string& planner, int jobs) {
  if (planner == "CForest" || planner == "AnytimePathShortening") {
    return std::max(1, std::min(config.parallelInstances, jobs));
  }
  return 1;
}

int problemShard(int problem, int count) {
  assert(count >= 1 && problem >= 0);
  return problem % count + 1;
}

std::vector<int> assignShards(const config::BenchmarkConfig& config, int count) {
  assert(count >= 1);
  const std::vector<TrialKey> trials = allTrials(config);
  // Greedy: each trial, in benchmark order, to the shard with the least expected work so far (the
  // lowest index on ties). Expected work is core-seconds: a CForest trial takes its instances' cores.
  std::vector<double> load(static_cast<std::size_t>(count), 0.0);
  std::vector<int> shard;
  shard.reserve(trials.size());
  for (const TrialKey& t : trials) {
    const double work = config.plannerTimeout * trialSlots(config, t.planner, config.parallelInstances);
    const auto k = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    load[k] += work;
    shard.push_back(static_cast<int>(k) + 1);
  }
  return shard;
}

std::string formatSummary(const ExperimentSummary& summary) {
  std::ostringstream o;
  o << "runs: " << summary.runsDone << " new, " << summary.runsSkipped
    << " already stored; problems generated: " << summary.problemsGenerated << "; wall time "
    << core::formatDuration(summary.wallSeconds) << "\n";
  for (const auto& [space, planners] : summary.bySpace) {
    o << space << ":\n";
    char line[256];
    std::snprintf(line, sizeof line, "  %-24s %5s %6s %6s %5s %6s %6s %5s\n", "planner", "runs", "exact",
                  "approx", "none", "crash", "abort", "oom");
    o << line;
    for (const auto& [name, s] : planners) {
      std::snprintf(line, sizeof line, "  %-24s %5d %6d %6d %5d %6d %6d %5d\n", name.c_str(), s.runs, s.exact,
                    s.approximate, s.none, s.crash, s.abort, s.outOfMemory);
      o << line;
    }
  }
  std::string failures;
  for (const auto& [space, planners] : summary.bySpace) {
    for (const auto& [name, s] : planners) {
      for (const auto& [why, n] : s.failures) {
        failures += "  " + space + " " + name + ": " + why + " x" + std::to_string(n) + "\n";
      }
    }
  }
  if (!failures.empty()) o << "planners that crashed or hung:\n" << failures;
  return o.str();
}

}  // namespace voxbench::bench
