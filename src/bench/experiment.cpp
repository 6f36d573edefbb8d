#include "voxbench/bench/experiment.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <sstream>

#include <ompl/config.h>
#include <ompl/util/Console.h>
#include <nlohmann/json.hpp>

#include "voxbench/bench/isolate.hpp"
#include "voxbench/bench/trial.hpp"
#include "voxbench/core/progress.hpp"
#include "voxbench/core/seed.hpp"
#include "voxbench/planning/planners.hpp"
#include "voxbench/planning/space.hpp"

namespace voxbench::bench {
using config::SpaceType;
using core::Error;

namespace {

constexpr std::uint64_t kSeedMask = 0x7FFFFFFFFFFFFFFFull;  // seeds fit SQLite's signed integers

bool inBounds(const config::Bounds& b, const core::Pose& p, bool planar) {
  return p.x >= b.minx && p.x <= b.maxx && p.y >= b.miny && p.y <= b.maxy &&
         (planar || (p.z >= b.minz && p.z <= b.maxz));
}

core::Result<core::Pose> samplePose(const config::BenchmarkConfig& config,
                                    const collision::CollisionChecker& checker, SpaceType space,
                                    std::mt19937_64& rng, const char* which, const core::Pose* awayFrom) {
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
    if (!inBounds(b, p, planar) || checker.collides(p)) continue;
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
        << (planar ? " or robot_z may put the box into the ground" : "");
  } else {
    why << ": " << valid << " were collision-free but none was at least " << config.minStartGoalDistance
        << " m (min_euclidean_dist_start_to_goal) from the start";
  }
  return Error{why.str()};
}

// Debian's ompl/config.h defines OMPL_VERSION as "", so build it from its parts.
std::string omplVersion() {
  return std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
         std::to_string(OMPL_PATCH_VERSION);
}

std::string hostName() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string cpuInfo() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model;
  int cores = 0;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      ++cores;
      if (model.empty()) model = line.substr(line.find(':') + 2);
    }
  }
  return model + " (" + std::to_string(cores) + " logical cores)";
}

std::string nowIso() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", std::gmtime(&t));
  return buf;
}

// Runs `work` the way the config says: in a child process, or here.
ChildOutcome isolated(const config::BenchmarkConfig& config, double budget,
                      const std::function<std::string()>& work) {
  if (config.isolation == config::Isolation::None) return runInProcess(work);
  ChildLimits limits;
  limits.wallSeconds = budget + config.killGrace;
  limits.memoryMb = config.maxMemoryMb;
  return runInChild(work, limits);
}

std::string failureKey(const RunRecord& r) {
  if (r.status == RunStatus::Abort) return "hung (killed at the time limit)";
  if (r.status == RunStatus::OutOfMemory) return "out of memory";
  return r.failure.empty() ? "crash" : r.failure;
}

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

std::string runLabel(const RunRecord& r) {
  return r.space + " problem " + std::to_string(r.problemIndex) + " run " + std::to_string(r.runIndex) + " " +
         r.planner;
}

}  // namespace

// One planner run, isolated; a failed child becomes a record with the matching status.
RunRecord executeTrial(const TrialSpec& spec) {
  const config::BenchmarkConfig& config = *spec.config;
  const bool fresh = config.isolation == config::Isolation::Process;
  ChildOutcome out = isolated(config, spec.timeLimit, [&spec, fresh] {
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    if (fresh) seedOmpl(spec.seed);
    return toJson(runTrial(spec));
  });
  if (out.kind == ChildOutcome::Kind::Ok) {
    auto rec = runFromJson(out.payload);
    if (rec) {
      if (fresh) {
        rec->wallTime = out.wallSeconds;
        rec->memoryMb = out.peakRssMb;
      }
      return std::move(rec.value());
    }
    out.kind = ChildOutcome::Kind::Error;
    out.message = rec.error().message;
  }
  RunRecord rec = emptyRecord(spec);
  rec.time = std::min(out.wallSeconds, spec.timeLimit + config.killGrace);
  rec.wallTime = out.wallSeconds;
  rec.memoryMb = out.peakRssMb;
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
  return rec;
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
                                                                SpaceType space, std::mt19937_64& rng) {
  auto start = samplePose(config, checker, space, rng, "start", nullptr);
  if (!start) return start.error();
  auto goal = samplePose(config, checker, space, rng, "goal", &start.value());
  if (!goal) return goal.error();
  return std::make_pair(start.value(), goal.value());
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

core::Result<ExperimentSummary> runExperiment(const config::BenchmarkConfig& config, const env::Map& map,
                                              const collision::CollisionChecker& checker, ResultStore& store,
                                              const ExperimentOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  ExperimentSummary summary;

  // Reproducibility: the resolved config goes with the results; a resumed run must match it.
  const std::string resolved = config::toYaml(config);
  auto stored = store.meta("config_yaml");
  if (!stored) return stored.error();
  if (stored.value() && *stored.value() != resolved) {
    return Error{store.path().string() + ": this database was started with a different configuration; " +
                 "resume it with the same config (see its vb_meta.config_yaml) or write to a new --out"};
  }
  if (!options.resume) {
    auto count = store.runCount();
    if (!count) return count.error();
    if (count.value() > 0) {
      return Error{store.path().string() + ": the database already holds " + std::to_string(count.value()) +
                   " runs; pass --resume to continue it, --force to start over, or choose another --out"};
    }
  }
  if (!stored.value()) {
    for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
             {"config_yaml", resolved},
             {"voxbench_version", VOXBENCH_VERSION},
             {"ompl_version", omplVersion()},
             {"hostname", hostName()},
             {"cpuinfo", cpuInfo()},
             {"started", nowIso()},
             {"map", map.source().string()},
             {"collision_checker", std::string(checker.name())},
             {"isolation", config.isolation == config::Isolation::Process ? "process" : "none"}}) {
      if (auto s = store.setMeta(k, v); !s) return s.error();
    }
  }

  if (config.isolation == config::Isolation::None) {
    seedOmpl(config.seed);  // once per process, before any RNG: in-process runs depend on their order
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  }
  core::Result<PlannerSettings> settings = options.plannerSettings
                                               ? core::Result<PlannerSettings>(*options.plannerSettings)
                                               : resolvePlannerSettings(config, map, checker);
  if (!settings) return settings.error();
  std::map<std::string, std::int64_t> plannerIds;
  for (const std::string& name : config.selectedPlanners) {
    std::string text;
    for (const auto& [k, v] : settings.value()[name]) text += k + " = " + v + "\n";
    auto id = store.ensurePlanner(name, text);
    if (!id) return id.error();
    plannerIds[name] = id.value();
  }

  // The work, in seconds of budget, for the progress bar's ETA.
  const auto nPlanners = static_cast<double>(config.selectedPlanners.size());
  const double perProblem = config.solvability.time + config.groundTruth.time;
  const double perRun = config.plannerTimeout;
  const double total = static_cast<double>(config.stateSpaces.size()) * config.epochs *
                       (perProblem + config.batchSize * nPlanners * perRun);
  core::Progress progress(options.progress, total);
  const int totalRuns = static_cast<int>(config.stateSpaces.size()) * config.epochs * config.batchSize *
                        static_cast<int>(config.selectedPlanners.size());
  int runOrdinal = 0;

  for (SpaceType space : config.stateSpaces) {
    const std::string spaceStr(config::spaceName(space));
    ExperimentRow row;
    row.name = spaceStr;
    row.timeLimit = config.plannerTimeout;
    row.memoryLimit = config.maxMemoryMb;
    row.runCount = config.epochs * config.batchSize;
    row.version = "OMPL " + omplVersion();
    row.hostname = hostName();
    row.cpuinfo = cpuInfo();
    row.date = nowIso();
    row.seed = std::to_string(config.seed);
    row.setup = resolved;
    auto expId = store.ensureExperiment(row);
    if (!expId) return expId.error();
    const auto expStart = std::chrono::steady_clock::now();

    for (int pi = 0; pi < config.epochs; ++pi) {
      auto found = store.findProblem(spaceStr, pi);
      if (!found) return found.error();
      Problem problem;
      if (found.value()) {
        problem = *found.value();
        progress.advance(perProblem);
      } else {
        // Generate: sample, check solvability, compute the ground truth.
        const std::uint64_t pseed = problemSeed(config, space, pi);
        std::mt19937_64 rng(pseed);
        bool accepted = false;
        std::string lastReason;
        for (int attempt = 0; attempt < config.maxProblemAttempts && !accepted; ++attempt) {
          progress.setLabel(spaceStr + " problem " + std::to_string(pi + 1) + "/" +
                            std::to_string(config.epochs) + ": candidate " + std::to_string(attempt + 1) +
                            " (solvability, ground truth)");
          auto cand = sampleCandidate(config, checker, space, rng);
          if (!cand) return Error{spaceStr + " problem " + std::to_string(pi) + ": " + cand.error().message};
          TrialSpec spec;
          spec.config = &config;
          spec.checker = &checker;
          spec.mapResolution = map.resolution();
          spec.space = space;
          spec.start = cand->first;
          spec.goal = cand->second;
          spec.problemIndex = pi;
          spec.runIndex = -1;
          spec.planner = config.solvability.planner;
          spec.timeLimit = config.solvability.time;
          spec.seed = core::deriveSeed(pseed, {static_cast<std::uint64_t>(attempt), 1}) & kSeedMask;
          const RunRecord solv = executeTrial(spec);
          if (solv.status != RunStatus::ExactSolution) {
            lastReason = "solvability check (" + spec.planner + ", " + std::to_string(spec.timeLimit) +
                         " s) found no exact solution: " + std::string(statusName(solv.status)) +
                         (solv.failure.empty() ? "" : " (" + solv.failure + ")");
            if (auto s = store.insertRejected(spaceStr, pi, attempt, lastReason); !s) return s.error();
            continue;
          }
          spec.planner = config.groundTruth.planner;
          spec.timeLimit = config.groundTruth.time;
          spec.runIndex = -2;
          spec.seed = core::deriveSeed(pseed, {static_cast<std::uint64_t>(attempt), 2}) & kSeedMask;
          const RunRecord gt = executeTrial(spec);
          // The better of the two exact solutions is the ground truth.
          const RunRecord& best =
              gt.status == RunStatus::ExactSolution && gt.metricLength <= solv.metricLength ? gt : solv;
          if (gt.status != RunStatus::ExactSolution) {
            lastReason =
                "ground truth (" + spec.planner + ") ended with " + std::string(statusName(gt.status)) +
                (gt.failure.empty() ? "" : " (" + gt.failure + ")") + "; the solvability path serves instead";
            if (auto s = store.insertRejected(spaceStr, pi, attempt, lastReason); !s) return s.error();
          }
          problem = Problem{};
          problem.space = spaceStr;
          problem.index = pi;
          problem.seed = pseed;
          problem.start = cand->first;
          problem.goal = cand->second;
          problem.attempts = attempt + 1;
          problem.gtPlanner = &best == &gt ? config.groundTruth.planner : config.solvability.planner;
          problem.gtTime = &best == &gt ? config.groundTruth.time : config.solvability.time;
          problem.gtStatus = best.status;
          problem.gtLength = best.length;
          problem.gtMetricLength = best.metricLength;
          problem.gtSmoothness = best.smoothness;
          problem.gtPath = best.interpolatedPath.empty() ? best.path : best.interpolatedPath;
          accepted = true;
        }
        if (!accepted) {
          return Error{spaceStr + " problem " + std::to_string(pi) + ": no solvable start/goal pair in " +
                       std::to_string(config.maxProblemAttempts) +
                       " attempts (max_problem_attempts); last: " + lastReason};
        }
        if (auto id = store.insertProblem(expId.value(), problem); !id) return id.error();
        ++summary.problemsGenerated;
        progress.advance(perProblem);
        progress.message(spaceStr + " problem " + std::to_string(pi) + ": ground truth " +
                         std::to_string(problem.gtMetricLength) + " m after " +
                         std::to_string(problem.attempts) + " candidate(s)");
      }

      for (int ri = 0; ri < config.batchSize; ++ri) {
        for (const std::string& planner : config.selectedPlanners) {
          ++runOrdinal;
          const std::int64_t pid = plannerIds[planner];
          auto has = store.hasRun(expId.value(), pid, pi, ri);
          if (!has) return has.error();
          if (has.value()) {
            ++summary.runsSkipped;
            progress.advance(perRun);
            continue;
          }
          TrialSpec spec;
          spec.config = &config;
          spec.checker = &checker;
          spec.mapResolution = map.resolution();
          spec.space = space;
          spec.planner = planner;
          spec.timeLimit = config.plannerTimeout;
          spec.start = problem.start;
          spec.goal = problem.goal;
          spec.problemIndex = pi;
          spec.runIndex = ri;
          spec.seed = runSeed(config, space, pi, planner, ri);
          spec.groundTruthMetres = problem.gtMetricLength;
          progress.setLabel("run " + std::to_string(runOrdinal) + "/" + std::to_string(totalRuns) + ": " +
                            spaceStr + " problem " + std::to_string(pi + 1) + "/" +
                            std::to_string(config.epochs) + " run " + std::to_string(ri + 1) + "/" +
                            std::to_string(config.batchSize) + " " + planner);
          const RunRecord rec = executeTrial(spec);
          if (auto id = store.insertRun(expId.value(), pid, problem.id, rec); !id) return id.error();
          ++summary.runsDone;
          if (rec.status == RunStatus::Crash || rec.status == RunStatus::Abort ||
              rec.status == RunStatus::OutOfMemory) {
            progress.message("warning: " + runLabel(rec) + ": " + std::string(statusName(rec.status)) + " (" +
                             rec.failure + "); recorded, continuing");
          }
          progress.advance(perRun);
        }
      }
      const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - expStart).count();
      if (auto s = store.setExperimentTotalTime(expId.value(), spent); !s) return s.error();
    }
  }
  progress.finish();
  // The summary covers every run in the database, including those of earlier (resumed) sessions.
  auto all = store.runs();
  if (!all) return all.error();
  summary.bySpace.clear();
  for (const StoredRun& r : all.value()) tally(summary.bySpace[r.record.space][r.record.planner], r.record);
  summary.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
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
