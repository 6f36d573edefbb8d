// The scheduler of runExperiment(): the phases of a benchmark over one results database, and the
// queue that runs their trials in children, up to `jobs` slots at once.
#include <algorithm>
#include <chrono>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include <ompl/util/Console.h>

#include "experiment_internal.hpp"
#include "voxbench/bench/experiment.hpp"
#include "voxbench/bench/ground_truth.hpp"
#include "voxbench/bench/isolate.hpp"
#include "voxbench/bench/problem_bounds.hpp"
#include "voxbench/bench/trial.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/core/progress.hpp"
#include "voxbench/core/seed.hpp"
#include "voxbench/planning/terrain.hpp"

namespace voxbench::bench {
using config::SpaceType;
using core::Error;
using core::Result;
using core::Status;

namespace {

constexpr const char* kStopped = "stopped by a signal";
constexpr int kGroundTruthRetries = 2;  // a crashed ground truth runs at most 3 times

std::string runLabel(const RunRecord& r) {
  return r.space + " problem " + std::to_string(r.problemIndex) + " run " + std::to_string(r.runIndex) + " " +
         r.planner;
}

// The phases of runExperiment(), over the state they share: the database's meta check, the
// planners' rows, then per space and problem the problem (stored or generated) and its runs.
class ExperimentRunner {
 public:
  ExperimentRunner(const config::BenchmarkConfig& config, const env::Map& map,
                   const collision::CollisionChecker& checker, ResultStore& store,
                   const ExperimentOptions& options, const planning::TerrainModel* terrain,
                   const collision::CollisionChecker* gtChecker)
      : config_(config),
        map_(map),
        checker_(checker),
        gtChecker_(gtChecker),
        terrain_(terrain),
        store_(store),
        options_(options),
        resolved_(config::toYaml(config)),
        perProblem_(config.solvability.time + config.groundTruth.time),
        perRun_(config.plannerTimeout),
        totalRuns_(static_cast<int>(config.stateSpaces.size()) * config.epochs * config.batchSize *
                   static_cast<int>(config.selectedPlanners.size())),
        jobs_(std::max(1, options.jobs)) {
    const std::vector<int> allowed = allowedCpus();
    for (int k = 0; k < jobs_; ++k) cpus_.push_back(allowed[static_cast<std::size_t>(k) % allowed.size()]);
    if (options.shard.count > 0) shardOf_ = assignShards(config, options.shard.count);
  }

  Status checkAndRecordMeta() {
    return bench::checkAndRecordMeta(store_, config_, map_, checker_, options_, resolved_);
  }
  Status registerPlanners();
  // The progress bar over the whole budget (problems and runs, in seconds).
  void startProgress();
  Status runSpace(SpaceType space);
  Result<ExperimentSummary> finish(std::chrono::steady_clock::time_point t0);

 private:
  // A trial to run, and what to do with its record (which may queue more tasks).
  struct Task {
    TrialSpec spec;
    int slots = 1;
    std::function<Status(RunRecord&&, std::deque<Task>&)> done;
    std::string cores;  // the cores its child was pinned to ("0,1"; empty: not pinned)
  };
  [[nodiscard]] ExperimentRow experimentRow(const std::string& spaceName) const;
  // Runs the tasks, up to jobs_ slots at once (each child on its own cores), in queue order.
  Status execute(std::deque<Task> queue);
  // The problems of `space` that the database does not hold: each sampled until the solvability
  // check solves a candidate, with the better of that path and the ground-truth run's as its
  // ground truth; stored in index order.
  Status generateProblems(SpaceType space, std::int64_t experimentId);
  // The runs of `space`'s problems that the database does not hold yet (of this shard only).
  Status runTrials(SpaceType space, std::int64_t experimentId);
  // Copies `space`'s problems from options_.problemsFrom (checked against this config).
  Status importProblems(SpaceType space, std::int64_t experimentId);
  [[nodiscard]] TrialSpec trialSpec(SpaceType space, const core::Pose& start, const core::Pose& goal,
                                    int problemIndex) const;

  const config::BenchmarkConfig& config_;
  const env::Map& map_;
  const collision::CollisionChecker& checker_;
  const collision::CollisionChecker* gtChecker_;  // ground_truth.checker's, when not checker_'s
  const planning::TerrainModel* terrain_;         // ground_model: terrain, else null
  ResultStore& store_;
  const ExperimentOptions& options_;
  const std::string resolved_;        // the resolved config, stored with the results
  const double perProblem_, perRun_;  // budget in seconds, for the progress bar's ETA
  int totalRuns_;                     // the runs this invocation is for (its shard's; none for problems only)
  std::optional<core::Progress> progress_;
  std::map<std::string, std::int64_t> plannerIds_;
  ExperimentSummary summary_;
  int runOrdinal_ = 0;
  int jobs_ = 1;
  std::chrono::steady_clock::time_point spaceStart_;
  std::vector<int> shardOf_;  // assignShards() when sharded, in allTrials() order
  std::optional<ResultStore> problemsFrom_;
  std::vector<int> cpus_;  // the cores the slots take, one per slot
};

// Reproducibility: the resolved config goes with the results, and a database continues only the
// experiment it was started with: the same meaning (settings, map content, checker), whatever the
// spelling of the paths that led to it.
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
  int problems = static_cast<int>(config_.stateSpaces.size()) * config_.epochs;
  if (options_.problemsOnly) {
    totalRuns_ = 0;
    if (options_.shard.count > 0) {
      int mine = 0;
      for (int g = 0; g < problems; ++g)
        mine += problemShard(g, options_.shard.count) == options_.shard.index;
      problems = mine;
    }
  } else if (!shardOf_.empty()) {
    totalRuns_ = static_cast<int>(std::count(shardOf_.begin(), shardOf_.end(), options_.shard.index));
  }
  progress_.emplace(options_.progress, problems * perProblem_ + totalRuns_ * perRun_);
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
  spaceStart_ = std::chrono::steady_clock::now();
  if (!options_.problemsFrom.empty()) {
    if (auto s = importProblems(space, expId.value()); !s) return s;
  }
  if (auto s = generateProblems(space, expId.value()); !s) return s;
  auto note = [this](const std::string& line) { progress_->message(line); };
  if (auto s = updateBounds(store_, config_, map_, checker_, terrain_, space, note); !s) return s;
  if (options_.problemsOnly) return {};
  if (auto s = runTrials(space, expId.value()); !s) return s;
  return updateBounds(store_, config_, map_, checker_, terrain_, space,
                      note);  // the best path may be a run's
}

Status ExperimentRunner::execute(std::deque<Task> queue) {
  ChildPool pool;
  std::map<int, Task> running;
  std::vector<int> slotOwner(static_cast<std::size_t>(jobs_), -1);
  int nextId = 0;
  auto freeSlots = [&] { return static_cast<int>(std::count(slotOwner.begin(), slotOwner.end(), -1)); };
  while (!queue.empty() || !running.empty()) {
    if (stopRequested()) return Error{kStopped};  // the pool kills the running children
    // Start what fits, in queue order (a wide task waits for its slots).
    while (!queue.empty() && freeSlots() >= std::min(queue.front().slots, jobs_)) {
      Task task = std::move(queue.front());
      queue.pop_front();
      if (config_.isolation == config::Isolation::None) {
        RunRecord rec = executeTrial(task.spec);
        if (stopRequested()) return Error{kStopped};  // a killed run is not a result
        if (auto s = task.done(std::move(rec), queue); !s) return s;
        continue;
      }
      const int id = nextId++;
      std::vector<int> cpus;
      for (std::size_t k = 0; k < slotOwner.size() && static_cast<int>(cpus.size()) < task.slots; ++k) {
        if (slotOwner[k] >= 0) continue;
        slotOwner[k] = id;
        cpus.push_back(cpus_[k]);
      }
      if (jobs_ == 1) cpus.clear();  // one job at a time: the process's own affinity
      const TrialSpec& spec = running.emplace(id, std::move(task)).first->second.spec;
      std::string error;
      if (!pool.start(id, trialWork(spec), trialLimits(spec), cpus, error)) {
        ChildOutcome failed;
        failed.message = error;
        Task t = std::move(running.at(id));
        running.erase(id);
        std::replace(slotOwner.begin(), slotOwner.end(), id, -1);
        if (auto s = t.done(recordFromOutcome(t.spec, std::move(failed)), queue); !s) return s;
        continue;
      }
      std::string cores;
      for (int c : cpus) {
        if (!cores.empty()) cores += ',';
        cores += std::to_string(c);
      }
      running.at(id).cores = cores;
    }
    if (running.empty()) continue;
    auto [id, outcome] = pool.next();
    if (outcome.kind == ChildOutcome::Kind::Stopped || stopRequested()) return Error{kStopped};
    Task task = std::move(running.at(id));
    running.erase(id);
    std::replace(slotOwner.begin(), slotOwner.end(), id, -1);
    RunRecord rec = recordFromOutcome(task.spec, std::move(outcome));
    rec.cores = task.cores;
    if (auto s = task.done(std::move(rec), queue); !s) return s;
  }
  return {};
}

Status ExperimentRunner::generateProblems(SpaceType space, std::int64_t experimentId) {
  const std::string spaceStr(config::spaceName(space));
  // One candidate search per missing problem, advanced by its tasks' records.
  struct Search {
    int index = 0;
    std::uint64_t seed = 0;
    std::mt19937_64 rng;
    int attempt = -1;
    std::pair<core::Pose, core::Pose> candidate{};
    RunRecord solvability;
    int gtRetry = 0;  // ground-truth runs crashed so far for this candidate
    std::string lastReason;
  };
  std::vector<std::unique_ptr<Search>> searches;
  std::map<int, Problem> made;  // generated, waiting for the lower indices to be stored
  int nextToStore = 0;
  const auto spaceIndex = static_cast<int>(
      std::find(config_.stateSpaces.begin(), config_.stateSpaces.end(), space) - config_.stateSpaces.begin());
  for (int pi = 0; pi < config_.epochs; ++pi) {
    if (options_.problemsOnly && options_.shard.count > 0 &&
        problemShard(spaceIndex * config_.epochs + pi, options_.shard.count) != options_.shard.index) {
      continue;  // another problem shard's
    }
    auto found = store_.findProblem(spaceStr, pi);
    if (!found) return found.error();
    if (found.value()) {
      progress_->advance(perProblem_);
      continue;
    }
    auto search = std::make_unique<Search>();
    search->index = pi;
    search->seed = problemSeed(config_, space, pi);
    search->rng.seed(search->seed);
    searches.push_back(std::move(search));
  }
  if (searches.empty()) return {};
  std::vector<int> missing;
  for (const auto& sp : searches) missing.push_back(sp->index);

  // Stores every generated problem whose lower-indexed missing problems are stored.
  auto storeReady = [&]() -> Status {
    while (nextToStore < static_cast<int>(missing.size())) {
      auto it = made.find(missing[static_cast<std::size_t>(nextToStore)]);
      if (it == made.end()) break;
      Problem& problem = it->second;
      if (auto id = store_.insertProblem(experimentId, problem); !id) return id.error();
      ++summary_.problemsGenerated;
      progress_->advance(perProblem_);
      progress_->message(spaceStr + " problem " + std::to_string(problem.index) + ": ground truth " +
                         std::to_string(problem.gtMetricLength) + " m after " +
                         std::to_string(problem.attempts) + " candidate(s)");
      made.erase(it);
      ++nextToStore;
    }
    return {};
  };

  // The next candidate's solvability task, or the error that no candidate is left.
  std::function<Status(Search&, std::deque<Task>&)> nextCandidate;
  std::function<Status(Search&, RunRecord&&, std::deque<Task>&)> onSolvability, onGroundTruth;
  std::function<Status(Search&, std::deque<Task>&)> groundTruthTask;
  nextCandidate = [&](Search& sp, std::deque<Task>& queue) -> Status {
    const int pi = sp.index;
    if (++sp.attempt >= config_.maxProblemAttempts) {
      return Error{spaceStr + " problem " + std::to_string(pi) + ": no solvable start/goal pair in " +
                   std::to_string(config_.maxProblemAttempts) +
                   " attempts (max_problem_attempts); last: " + sp.lastReason};
    }
    progress_->setLabel(spaceStr + " problem " + std::to_string(pi + 1) + "/" +
                        std::to_string(config_.epochs) + ": candidate " + std::to_string(sp.attempt + 1) +
                        " (solvability, ground truth)");
    auto cand = sampleCandidate(config_, checker_, space, sp.rng, terrain_);
    if (!cand) return Error{spaceStr + " problem " + std::to_string(pi) + ": " + cand.error().message};
    sp.candidate = *cand;
    Task task;
    task.spec = trialSpec(space, cand->first, cand->second, pi);
    task.spec.runIndex = -1;
    task.spec.planner = config_.solvability.planner;
    task.spec.timeLimit = config_.solvability.time;
    task.spec.problemMakerParams = &config_.solvability.params;
    // A candidate is solvable as soon as one path is known. The `planner` method keeps today's
    // full-time check, whose path may still be the better reference (records as before methods).
    task.spec.stopAtFirstExact = config_.groundTruth.method != config::GroundTruthMethod::Planner;
    task.spec.seed = core::deriveSeed(sp.seed, {static_cast<std::uint64_t>(sp.attempt), 1}) & kSeedMask;
    task.slots = trialSlots(config_, task.spec.planner, jobs_);
    task.done = [&sp, &onSolvability](RunRecord&& r, std::deque<Task>& q) {
      return onSolvability(sp, std::move(r), q);
    };
    queue.push_back(std::move(task));
    return {};
  };
  onSolvability = [&](Search& sp, RunRecord&& solv, std::deque<Task>& queue) -> Status {
    if (solv.status != RunStatus::ExactSolution) {
      sp.lastReason = "solvability check (" + config_.solvability.planner + ", " +
                      std::to_string(config_.solvability.time) +
                      " s) found no exact solution: " + std::string(statusName(solv.status)) +
                      (solv.failure.empty() ? "" : " (" + solv.failure + ")");
      if (auto s = store_.insertRejected(spaceStr, sp.index, sp.attempt, sp.lastReason); !s) return s.error();
      return nextCandidate(sp, queue);
    }
    sp.solvability = std::move(solv);
    sp.gtRetry = 0;
    return groundTruthTask(sp, queue);
  };
  // The ground-truth run of the accepted candidate; a crashed one runs again with a derived seed.
  groundTruthTask = [&](Search& sp, std::deque<Task>& queue) -> Status {
    Task task;
    task.spec = trialSpec(space, sp.candidate.first, sp.candidate.second, sp.index);
    task.spec.runIndex = -2;
    task.spec.planner = config_.groundTruth.planner;
    task.spec.timeLimit = config_.groundTruth.time;
    task.spec.problemMakerParams = &config_.groundTruth.params;
    task.spec.groundTruth = &config_.groundTruth;
    if (gtChecker_ != nullptr) task.spec.checker = gtChecker_;
    const auto attempt = static_cast<std::uint64_t>(sp.attempt);
    task.spec.seed =
        (sp.gtRetry == 0 ? core::deriveSeed(sp.seed, {attempt, 2})
                         : core::deriveSeed(sp.seed, {attempt, 2, static_cast<std::uint64_t>(sp.gtRetry)})) &
        kSeedMask;
    task.slots = trialSlots(config_, task.spec.planner, jobs_);
    task.done = [&sp, &onGroundTruth](RunRecord&& r, std::deque<Task>& q) {
      return onGroundTruth(sp, std::move(r), q);
    };
    // The ground truth goes first: it is the long task, and its problem's runs wait for it.
    queue.push_front(std::move(task));
    return {};
  };
  onGroundTruth = [&](Search& sp, RunRecord&& gt, std::deque<Task>& queue) -> Status {
    const RunRecord& solv = sp.solvability;
    // A path found with ground_truth.checker counts only if the config's own checker accepts it.
    if (gtChecker_ != nullptr && gt.status == RunStatus::ExactSolution &&
        !validPath(trialSpec(space, sp.candidate.first, sp.candidate.second, sp.index), gt.path)) {
      gt.status = RunStatus::Unknown;
      gt.failure = "its path, found with the " + config_.groundTruth.checker + " checker, fails the " +
                   config_.collisionChecker + " checker";
    }
    if (gt.status != RunStatus::ExactSolution) {
      sp.lastReason = "ground truth (" + config_.groundTruth.planner + ", seed " + std::to_string(gt.seed) +
                      ") ended with " + std::string(statusName(gt.status)) +
                      (gt.failure.empty() ? "" : " (" + gt.failure + ")");
      if (auto s = store_.insertRejected(spaceStr, sp.index, sp.attempt, sp.lastReason); !s) return s.error();
      // A crashed ground truth is run again with a derived seed, a bounded number of times.
      if (gt.status == RunStatus::Crash && sp.gtRetry < kGroundTruthRetries) {
        ++sp.gtRetry;
        return groundTruthTask(sp, queue);
      }
    }
    // The better of the two exact solutions is the ground truth.
    const bool gtBest = gt.status == RunStatus::ExactSolution && gt.metricLength <= solv.metricLength;
    const RunRecord& best = gtBest ? gt : solv;
    const bool degraded = gt.status != RunStatus::ExactSolution;
    if (degraded) {
      progress_->message("warning: " + spaceStr + " problem " + std::to_string(sp.index) + ": ground truth " +
                         config_.groundTruth.planner + " ended with " + std::string(statusName(gt.status)) +
                         (gt.failure.empty() ? "" : " (" + gt.failure + ")") +
                         (gt.status == RunStatus::Crash ? " on " + std::to_string(sp.gtRetry + 1) + " seeds"
                                                        : std::string()) +
                         "; reference degraded to the " + config_.solvability.planner + " solvability path");
    }
    Problem problem;
    problem.space = spaceStr;
    problem.index = sp.index;
    problem.seed = sp.seed;
    problem.start = sp.candidate.first;
    problem.goal = sp.candidate.second;
    problem.attempts = sp.attempt + 1;
    problem.gtPlanner = gtBest ? config_.groundTruth.planner : config_.solvability.planner;
    problem.gtTime = gtBest ? config_.groundTruth.time : config_.solvability.time;
    problem.gtStatus = best.status;
    problem.gtLength = best.length;
    problem.gtMetricLength = best.metricLength;
    problem.gtSmoothness = best.smoothness;
    problem.gtPath = best.interpolatedPath.empty() ? best.path : best.interpolatedPath;
    problem.gtRawPath = best.path;
    problem.gtDegraded = degraded;
    problem.gtMethod = gtBest ? std::string(config::groundTruthMethodName(config_.groundTruth.method))
                              : std::string("solvability_check");
    problem.gtSeconds = gt.time;
    problem.solvabilitySeconds = solv.time;
    made.emplace(sp.index, std::move(problem));
    return storeReady();
  };

  std::deque<Task> queue;
  for (const auto& sp : searches) {
    if (auto s = nextCandidate(*sp, queue); !s) return s;
  }
  return execute(std::move(queue));
}

Status ExperimentRunner::importProblems(SpaceType space, std::int64_t experimentId) {
  const std::string from = options_.problemsFrom.string();
  if (!problemsFrom_) {
    auto opened = ResultStore::openReadOnly(options_.problemsFrom);
    if (!opened) return opened.error();
    auto yaml = opened->meta("config_yaml");
    if (!yaml) return yaml.error();
    if (!yaml.value())
      return Error{from + ": holds no configuration (vb_meta.config_yaml): not a problems database"};
    auto theirs = config::parseConfig(**yaml, from + ":vb_meta.config_yaml",
                                      options_.problemsFrom.parent_path(), {.requireFiles = false});
    if (!theirs) return theirs.error();
    const std::string a = problemSetYaml(theirs.value()), b = problemSetYaml(config_);
    if (a != b) {
      // Name the first setting that differs.
      std::istringstream sa(a), sb(b);
      std::string la, lb;
      while (std::getline(sa, la) && std::getline(sb, lb) && la == lb) {
      }
      return Error{from + ": its problems were made with another configuration: it has `" + la +
                   "` where this config has `" + lb + "`"};
    }
    problemsFrom_.emplace(std::move(opened.value()));
  }
  const std::string spaceStr(config::spaceName(space));
  for (int pi = 0; pi < config_.epochs; ++pi) {
    auto theirs = problemsFrom_->findProblem(spaceStr, pi);
    if (!theirs) return theirs.error();
    if (!theirs.value()) {
      return Error{from + ": has no " + spaceStr + " problem " + std::to_string(pi) +
                   "; complete it with `voxbench run CONFIG --problems-only --out " + from + " --resume`"};
    }
    auto ours = store_.findProblem(spaceStr, pi);
    if (!ours) return ours.error();
    if (ours.value()) {
      if (ours.value()->seed != theirs.value()->seed || ours.value()->start != theirs.value()->start ||
          ours.value()->goal != theirs.value()->goal) {
        return Error{store_.path().string() + ": its " + spaceStr + " problem " + std::to_string(pi) +
                     " differs from " + from + "'s: it was made from another problems database"};
      }
      continue;
    }
    Problem copy = *theirs.value();
    if (auto id = store_.insertProblem(experimentId, copy); !id) return id.error();
  }
  return {};
}

Status ExperimentRunner::runTrials(SpaceType space, std::int64_t experimentId) {
  const std::string spaceStr(config::spaceName(space));
  const auto expStart = spaceStart_;
  std::deque<Task> queue;
  const auto spaceIndex = static_cast<std::size_t>(
      std::find(config_.stateSpaces.begin(), config_.stateSpaces.end(), space) - config_.stateSpaces.begin());
  const std::size_t nPlanners = config_.selectedPlanners.size();
  for (int pi = 0; pi < config_.epochs; ++pi) {
    auto found = store_.findProblem(spaceStr, pi);
    if (!found) return found.error();
    if (!found.value())
      return Error{store_.path().string() + ": " + spaceStr + " problem " + std::to_string(pi) +
                   " is missing after problem generation"};
    const Problem& problem = *found.value();
    for (int ri = 0; ri < config_.batchSize; ++ri) {
      for (std::size_t k = 0; k < nPlanners; ++k) {
        const std::string& planner = config_.selectedPlanners[k];
        if (!shardOf_.empty()) {
          const std::size_t trial =
              ((spaceIndex * static_cast<std::size_t>(config_.epochs) + static_cast<std::size_t>(pi)) *
                   static_cast<std::size_t>(config_.batchSize) +
               static_cast<std::size_t>(ri)) *
                  nPlanners +
              k;
          if (shardOf_[trial] != options_.shard.index) continue;
        }
        const std::int64_t pid = plannerIds_[planner];
        auto has = store_.hasRun(experimentId, pid, pi, ri);
        if (!has) return has.error();
        if (has.value()) {
          ++runOrdinal_;
          ++summary_.runsSkipped;
          progress_->advance(perRun_);
          continue;
        }
        Task task;
        task.spec = trialSpec(space, problem.start, problem.goal, pi);
        task.spec.planner = planner;
        task.spec.timeLimit = config_.plannerTimeout;
        task.spec.runIndex = ri;
        task.spec.seed = runSeed(config_, space, pi, planner, ri);
        task.spec.groundTruthMetres = problem.gtMetricLength;
        task.slots = trialSlots(config_, planner, jobs_);
        const std::int64_t problemId = problem.id;
        const std::string label = spaceStr + " problem " + std::to_string(pi + 1) + "/" +
                                  std::to_string(config_.epochs) + " run " + std::to_string(ri + 1) + "/" +
                                  std::to_string(config_.batchSize) + " " + planner;
        task.done = [this, experimentId, pid, problemId, label, expStart](RunRecord&& rec,
                                                                          std::deque<Task>&) -> Status {
          ++runOrdinal_;
          if (auto id = store_.insertRun(experimentId, pid, problemId, rec); !id) return id.error();
          ++summary_.runsDone;
          if (rec.status == RunStatus::Crash || rec.status == RunStatus::Abort ||
              rec.status == RunStatus::OutOfMemory) {
            progress_->message("warning: " + runLabel(rec) + ": " + std::string(statusName(rec.status)) +
                               " (" + rec.failure + "); recorded, continuing");
          }
          progress_->setLabel("run " + std::to_string(runOrdinal_) + "/" + std::to_string(totalRuns_) +
                              " done: " + label);
          progress_->advance(perRun_);
          const double spent =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - expStart).count();
          if (auto s = store_.setExperimentTotalTime(experimentId, spent); !s) return s.error();
          return Status{};
        };
        queue.push_back(std::move(task));
      }
    }
  }
  return execute(std::move(queue));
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
  // ground_truth.checker, when it differs from the config's: built once, shared by every search.
  std::unique_ptr<collision::CollisionChecker> gtChecker;
  if (!config.groundTruth.checker.empty() && config.groundTruth.checker != config.collisionChecker) {
    auto made = collision::makeChecker(config.groundTruth.checker, map, config.robotBody);
    if (!made) return made.error();
    gtChecker = std::move(made.value());
  }
  ExperimentRunner runner(config, map, checker, store, options, terrain.get(), gtChecker.get());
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

}  // namespace voxbench::bench
