#include "voxbench/bench/experiment.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <map>
#include <optional>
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
#include "voxbench/planning/terrain.hpp"

namespace voxbench::bench {
using config::SpaceType;
using core::Error;
using core::Result;
using core::Status;

namespace {

constexpr std::uint64_t kSeedMask = 0x7FFFFFFFFFFFFFFFull;  // seeds fit SQLite's signed integers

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
                                                                SpaceType space, std::mt19937_64& rng,
                                                                const planning::TerrainModel* terrain) {
  auto start = samplePose(config, checker, space, rng, "start", nullptr, terrain);
  if (!start) return start.error();
  auto goal = samplePose(config, checker, space, rng, "goal", &start.value(), terrain);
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

namespace {

// The phases of runExperiment(), over the state they share: the database's meta check, the
// planners' rows, then per space and problem the problem (stored or generated) and its runs.
class ExperimentRunner {
 public:
  ExperimentRunner(const config::BenchmarkConfig& config, const env::Map& map,
                   const collision::CollisionChecker& checker, ResultStore& store,
                   const ExperimentOptions& options, const planning::TerrainModel* terrain)
      : config_(config),
        map_(map),
        checker_(checker),
        terrain_(terrain),
        store_(store),
        options_(options),
        resolved_(config::toYaml(config)),
        perProblem_(config.solvability.time + config.groundTruth.time),
        perRun_(config.plannerTimeout),
        totalRuns_(static_cast<int>(config.stateSpaces.size()) * config.epochs * config.batchSize *
                   static_cast<int>(config.selectedPlanners.size())) {}

  Status checkAndRecordMeta();
  Status registerPlanners();
  // The progress bar over the whole budget (problems and runs, in seconds).
  void startProgress();
  Status runSpace(SpaceType space);
  Result<ExperimentSummary> finish(std::chrono::steady_clock::time_point t0);

 private:
  [[nodiscard]] ExperimentRow experimentRow(const std::string& spaceName) const;
  // The problem `index` of `space`: sampled until the solvability check solves a candidate, with
  // the better of that path and the ground-truth run's as its ground truth.
  Result<Problem> generateProblem(SpaceType space, int index);
  // The runs of one problem that the database does not hold yet.
  Status runProblem(SpaceType space, std::int64_t experimentId, const Problem& problem);
  [[nodiscard]] TrialSpec trialSpec(SpaceType space, const core::Pose& start, const core::Pose& goal,
                                    int problemIndex) const;

  const config::BenchmarkConfig& config_;
  const env::Map& map_;
  const collision::CollisionChecker& checker_;
  const planning::TerrainModel* terrain_;  // ground_model: terrain, else null
  ResultStore& store_;
  const ExperimentOptions& options_;
  const std::string resolved_;        // the resolved config, stored with the results
  const double perProblem_, perRun_;  // budget in seconds, for the progress bar's ETA
  const int totalRuns_;
  std::optional<core::Progress> progress_;
  std::map<std::string, std::int64_t> plannerIds_;
  ExperimentSummary summary_;
  int runOrdinal_ = 0;
};

// Reproducibility: the resolved config goes with the results; a resumed run must match it.
Status ExperimentRunner::checkAndRecordMeta() {
  auto stored = store_.meta("config_yaml");
  if (!stored) return stored.error();
  if (stored.value() && *stored.value() != resolved_) {
    return Error{store_.path().string() + ": this database was started with a different configuration; " +
                 "resume it with the same config (see its vb_meta.config_yaml) or write to a new --out"};
  }
  if (!options_.resume) {
    auto count = store_.runCount();
    if (!count) return count.error();
    if (count.value() > 0) {
      return Error{store_.path().string() + ": the database already holds " + std::to_string(count.value()) +
                   " runs; pass --resume to continue it, --force to start over, or choose another --out"};
    }
  }
  if (stored.value()) return {};
  for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
           {"config_yaml", resolved_},
           {"voxbench_version", VOXBENCH_VERSION},
           {"ompl_version", omplVersion()},
           {"hostname", hostName()},
           {"cpuinfo", cpuInfo()},
           {"started", nowIso()},
           {"map", map_.source().string()},
           {"collision_checker", std::string(checker_.name())},
           {"isolation", config_.isolation == config::Isolation::Process ? "process" : "none"}}) {
    if (auto s = store_.setMeta(k, v); !s) return s.error();
  }
  return {};
}

Status ExperimentRunner::registerPlanners() {
  core::Result<PlannerSettings> settings = options_.plannerSettings
                                               ? core::Result<PlannerSettings>(*options_.plannerSettings)
                                               : resolvePlannerSettings(config_, map_, checker_);
  if (!settings) return settings.error();
  for (const std::string& name : config_.selectedPlanners) {
    std::string text;
    for (const auto& [k, v] : settings.value()[name]) text += k + " = " + v + "\n";
    auto id = store_.ensurePlanner(name, text);
    if (!id) return id.error();
    plannerIds_[name] = id.value();
  }
  return {};
}

void ExperimentRunner::startProgress() {
  const auto nPlanners = static_cast<double>(config_.selectedPlanners.size());
  progress_.emplace(options_.progress, static_cast<double>(config_.stateSpaces.size()) * config_.epochs *
                                           (perProblem_ + config_.batchSize * nPlanners * perRun_));
}

ExperimentRow ExperimentRunner::experimentRow(const std::string& spaceName) const {
  ExperimentRow row;
  row.name = spaceName;
  row.timeLimit = config_.plannerTimeout;
  row.memoryLimit = config_.maxMemoryMb;
  row.runCount = config_.epochs * config_.batchSize;
  row.version = "OMPL " + omplVersion();
  row.hostname = hostName();
  row.cpuinfo = cpuInfo();
  row.date = nowIso();
  row.seed = std::to_string(config_.seed);
  row.setup = resolved_;
  return row;
}

TrialSpec ExperimentRunner::trialSpec(SpaceType space, const core::Pose& start, const core::Pose& goal,
                                      int problemIndex) const {
  TrialSpec spec;
  spec.config = &config_;
  spec.checker = &checker_;
  spec.mapResolution = map_.resolution();
  spec.terrain = terrain_;
  spec.space = space;
  spec.start = start;
  spec.goal = goal;
  spec.problemIndex = problemIndex;
  return spec;
}

Status ExperimentRunner::runSpace(SpaceType space) {
  const std::string spaceStr(config::spaceName(space));
  auto expId = store_.ensureExperiment(experimentRow(spaceStr));
  if (!expId) return expId.error();
  const auto expStart = std::chrono::steady_clock::now();
  for (int pi = 0; pi < config_.epochs; ++pi) {
    auto found = store_.findProblem(spaceStr, pi);
    if (!found) return found.error();
    Problem problem;
    if (found.value()) {
      problem = *found.value();
      progress_->advance(perProblem_);
    } else {
      auto made = generateProblem(space, pi);
      if (!made) return made.error();
      problem = std::move(made.value());
      if (auto id = store_.insertProblem(expId.value(), problem); !id) return id.error();
      ++summary_.problemsGenerated;
      progress_->advance(perProblem_);
      progress_->message(spaceStr + " problem " + std::to_string(pi) + ": ground truth " +
                         std::to_string(problem.gtMetricLength) + " m after " +
                         std::to_string(problem.attempts) + " candidate(s)");
    }
    if (auto s = runProblem(space, expId.value(), problem); !s) return s;
    const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - expStart).count();
    if (auto s = store_.setExperimentTotalTime(expId.value(), spent); !s) return s.error();
  }
  return {};
}

Result<Problem> ExperimentRunner::generateProblem(SpaceType space, int pi) {
  const std::string spaceStr(config::spaceName(space));
  const std::uint64_t pseed = problemSeed(config_, space, pi);
  std::mt19937_64 rng(pseed);
  std::string lastReason;
  for (int attempt = 0; attempt < config_.maxProblemAttempts; ++attempt) {
    progress_->setLabel(spaceStr + " problem " + std::to_string(pi + 1) + "/" +
                        std::to_string(config_.epochs) + ": candidate " + std::to_string(attempt + 1) +
                        " (solvability, ground truth)");
    auto cand = sampleCandidate(config_, checker_, space, rng, terrain_);
    if (!cand) return Error{spaceStr + " problem " + std::to_string(pi) + ": " + cand.error().message};
    TrialSpec spec = trialSpec(space, cand->first, cand->second, pi);
    spec.runIndex = -1;
    spec.planner = config_.solvability.planner;
    spec.timeLimit = config_.solvability.time;
    spec.seed = core::deriveSeed(pseed, {static_cast<std::uint64_t>(attempt), 1}) & kSeedMask;
    const RunRecord solv = executeTrial(spec);
    if (solv.status != RunStatus::ExactSolution) {
      lastReason = "solvability check (" + spec.planner + ", " + std::to_string(spec.timeLimit) +
                   " s) found no exact solution: " + std::string(statusName(solv.status)) +
                   (solv.failure.empty() ? "" : " (" + solv.failure + ")");
      if (auto s = store_.insertRejected(spaceStr, pi, attempt, lastReason); !s) return s.error();
      continue;
    }
    spec.planner = config_.groundTruth.planner;
    spec.timeLimit = config_.groundTruth.time;
    spec.runIndex = -2;
    spec.seed = core::deriveSeed(pseed, {static_cast<std::uint64_t>(attempt), 2}) & kSeedMask;
    const RunRecord gt = executeTrial(spec);
    // The better of the two exact solutions is the ground truth.
    const RunRecord& best =
        gt.status == RunStatus::ExactSolution && gt.metricLength <= solv.metricLength ? gt : solv;
    if (gt.status != RunStatus::ExactSolution) {
      lastReason = "ground truth (" + spec.planner + ") ended with " + std::string(statusName(gt.status)) +
                   (gt.failure.empty() ? "" : " (" + gt.failure + ")") +
                   "; the solvability path serves instead";
      if (auto s = store_.insertRejected(spaceStr, pi, attempt, lastReason); !s) return s.error();
    }
    Problem problem;
    problem.space = spaceStr;
    problem.index = pi;
    problem.seed = pseed;
    problem.start = cand->first;
    problem.goal = cand->second;
    problem.attempts = attempt + 1;
    problem.gtPlanner = &best == &gt ? config_.groundTruth.planner : config_.solvability.planner;
    problem.gtTime = &best == &gt ? config_.groundTruth.time : config_.solvability.time;
    problem.gtStatus = best.status;
    problem.gtLength = best.length;
    problem.gtMetricLength = best.metricLength;
    problem.gtSmoothness = best.smoothness;
    problem.gtPath = best.interpolatedPath.empty() ? best.path : best.interpolatedPath;
    return problem;
  }
  return Error{spaceStr + " problem " + std::to_string(pi) + ": no solvable start/goal pair in " +
               std::to_string(config_.maxProblemAttempts) +
               " attempts (max_problem_attempts); last: " + lastReason};
}

Status ExperimentRunner::runProblem(SpaceType space, std::int64_t experimentId, const Problem& problem) {
  const std::string spaceStr(config::spaceName(space));
  const int pi = problem.index;
  for (int ri = 0; ri < config_.batchSize; ++ri) {
    for (const std::string& planner : config_.selectedPlanners) {
      ++runOrdinal_;
      const std::int64_t pid = plannerIds_[planner];
      auto has = store_.hasRun(experimentId, pid, pi, ri);
      if (!has) return has.error();
      if (has.value()) {
        ++summary_.runsSkipped;
        progress_->advance(perRun_);
        continue;
      }
      TrialSpec spec = trialSpec(space, problem.start, problem.goal, pi);
      spec.planner = planner;
      spec.timeLimit = config_.plannerTimeout;
      spec.runIndex = ri;
      spec.seed = runSeed(config_, space, pi, planner, ri);
      spec.groundTruthMetres = problem.gtMetricLength;
      progress_->setLabel("run " + std::to_string(runOrdinal_) + "/" + std::to_string(totalRuns_) + ": " +
                          spaceStr + " problem " + std::to_string(pi + 1) + "/" +
                          std::to_string(config_.epochs) + " run " + std::to_string(ri + 1) + "/" +
                          std::to_string(config_.batchSize) + " " + planner);
      const RunRecord rec = executeTrial(spec);
      if (auto id = store_.insertRun(experimentId, pid, problem.id, rec); !id) return id.error();
      ++summary_.runsDone;
      if (rec.status == RunStatus::Crash || rec.status == RunStatus::Abort ||
          rec.status == RunStatus::OutOfMemory) {
        progress_->message("warning: " + runLabel(rec) + ": " + std::string(statusName(rec.status)) + " (" +
                           rec.failure + "); recorded, continuing");
      }
      progress_->advance(perRun_);
    }
  }
  return {};
}

// The summary covers every run in the database, including those of earlier (resumed) sessions.
Result<ExperimentSummary> ExperimentRunner::finish(std::chrono::steady_clock::time_point t0) {
  progress_->finish();
  auto all = store_.runs();
  if (!all) return all.error();
  summary_.bySpace.clear();
  for (const StoredRun& r : all.value()) tally(summary_.bySpace[r.record.space][r.record.planner], r.record);
  summary_.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary_;
}

}  // namespace

core::Result<ExperimentSummary> runExperiment(const config::BenchmarkConfig& config, const env::Map& map,
                                              const collision::CollisionChecker& checker, ResultStore& store,
                                              const ExperimentOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<planning::TerrainModel> terrain;
  if (config.groundModel == config::GroundModel::Terrain) {
    auto made = planning::makeTerrain(map, config);
    if (!made) return made.error();
    terrain = std::move(made.value());
  }
  ExperimentRunner runner(config, map, checker, store, options, terrain.get());
  if (auto s = runner.checkAndRecordMeta(); !s) return s.error();
  if (config.isolation == config::Isolation::None) {
    seedOmpl(config.seed);  // once per process, before any RNG: in-process runs depend on their order
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  }
  if (auto s = runner.registerPlanners(); !s) return s.error();
  runner.startProgress();
  for (SpaceType space : config.stateSpaces) {
    if (auto s = runner.runSpace(space); !s) return s.error();
  }
  return runner.finish(t0);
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
