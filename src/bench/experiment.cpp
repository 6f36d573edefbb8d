#include "voxbench/bench/experiment.hpp"

#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <ctime>
#include <deque>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include <ompl/config.h>
#include <ompl/util/Console.h>
#include <nlohmann/json.hpp>

#include "voxbench/bench/ground_truth.hpp"
#include "voxbench/bench/isolate.hpp"
#include "voxbench/bench/problem_bounds.hpp"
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

constexpr const char* kStopped = "stopped by a signal";
constexpr int kGroundTruthRetries = 2;                      // a crashed ground truth runs at most 3 times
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

struct Fingerprint {
  std::string hash;  // 16 hex digits
  std::uintmax_t size = 0;
};

// FNV-1a (64-bit) of the file's bytes, and its size: what identifies a map's content.
Result<Fingerprint> fileFingerprint(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path.string() + ": cannot read the map to fingerprint it"};
  std::uint64_t h = 0xcbf29ce484222325ull;
  std::uintmax_t size = 0;
  std::vector<char> buf(1 << 20);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(buf[i])) * 0x100000001b3ull;
    size += n;
  }
  if (in.bad()) return Error{path.string() + ": read error while fingerprinting the map"};
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return Fingerprint{hex, size};
}

// The experiment's meaning: every setting, without the names of the files that led to it (the
// config's own name, the output path, the map's path: the map counts by its content).
std::string meaningYaml(const config::BenchmarkConfig& config) {
  config::BenchmarkConfig c = config;
  c.sourceFile.clear();
  c.resultsOutputFile.clear();
  c.octomapFile.clear();
  for (auto& [planner, params] : c.plannerParams) {
    for (auto& p : params) p.line = 0;
  }
  for (auto* params : {&c.solvability.params, &c.groundTruth.params}) {
    for (auto& p : *params) p.line = 0;
  }
  return config::toYaml(c);
}

// The top-level keys whose YAML differs between two toYaml() texts, with both values when short.
std::string describeYamlDifference(const std::string& was, const std::string& now) {
  auto blocks = [](const std::string& text) {
    std::map<std::string, std::string> out;
    std::istringstream in(text);
    std::string line, key;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      if (line[0] != ' ' && line[0] != '-') {
        key = line.substr(0, line.find(':'));
        out[key] = line.substr(std::min(line.size(), key.size() + 1));
      } else {
        out[key] += "\n" + line;
      }
    }
    return out;
  };
  const auto a = blocks(was), b = blocks(now);
  std::string out;
  auto trim = [](std::string v) {
    while (!v.empty() && v.front() == ' ') v.erase(0, 1);
    return v.find('\n') == std::string::npos && v.size() <= 40 ? v : std::string("...");
  };
  for (const auto& [key, value] : b) {
    auto it = a.find(key);
    if (it != a.end() && it->second == value) continue;
    out += (out.empty() ? "" : ", ") + key + ": " +
           (it == a.end() ? std::string("(absent)") : trim(it->second)) + " in the database, " + trim(value) +
           " now";
  }
  for (const auto& [key, value] : a) {
    if (!b.count(key)) out += (out.empty() ? "" : ", ") + key + ": absent now";
  }
  return out.empty() ? "its settings differ" : out;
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

}  // namespace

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

namespace {
// Slots a trial takes: CForest and APS plan in parallel_instances threads, each on its own core.
int trialSlots(const config::BenchmarkConfig& config, const std::string& planner, int jobs) {
  if (planner == "CForest" || planner == "AnytimePathShortening") {
    return std::max(1, std::min(config.parallelInstances, jobs));
  }
  return 1;
}
}  // namespace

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
                   static_cast<int>(config.selectedPlanners.size())),
        jobs_(std::max(1, options.jobs)) {
    const std::vector<int> allowed = allowedCpus();
    for (int k = 0; k < jobs_; ++k) cpus_.push_back(allowed[static_cast<std::size_t>(k) % allowed.size()]);
    if (options.shard.count > 0) shardOf_ = assignShards(config, options.shard.count);
  }

  Status checkAndRecordMeta();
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
  [[nodiscard]] Result<std::string> identityDifference(
      const std::vector<std::pair<std::string, std::string>>& identity);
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
  const planning::TerrainModel* terrain_;  // ground_model: terrain, else null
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
Status ExperimentRunner::checkAndRecordMeta() {
  auto fingerprint = fileFingerprint(map_.source());
  if (!fingerprint) return fingerprint.error();
  const std::vector<std::pair<std::string, std::string>> identity = {
      {"experiment", meaningYaml(config_)},
      {"map_hash", fingerprint->hash},
      {"map_size", std::to_string(fingerprint->size)},
      {"collision_checker", std::string(checker_.name())}};
  auto stored = store_.meta("config_yaml");
  if (!stored) return stored.error();
  auto runs = store_.runCount();
  if (!runs) return runs.error();
  if (stored.value()) {
    auto difference = identityDifference(identity);
    if (!difference) return difference.error();
    if (!difference->empty()) {
      if (runs.value() > 0) {
        return Error{store_.path().string() + ": this database holds another experiment (" + *difference +
                     "); run it with the config it was started with (vb_meta.config_yaml), write to a new "
                     "--out, or --force to delete its " +
                     std::to_string(runs.value()) + " runs and start over"};
      }
      // No run is stored: nothing is lost by starting the corrected experiment here.
      if (auto s = store_.clearExperiment(); !s) return s.error();
      stored.value().reset();
    }
  }
  const std::string shard = options_.shard.count > 0 ? std::to_string(options_.shard.index) + "/" +
                                                           std::to_string(options_.shard.count)
                                                     : std::string("all");
  auto storedShard = store_.meta("shard");
  if (!storedShard) return storedShard.error();
  if (storedShard.value() && *storedShard.value() != shard) {
    return Error{store_.path().string() + ": this database holds shard " + *storedShard.value() + "; shard " +
                 shard + " must go to its own --out (one database per shard)"};
  }
  if (!storedShard.value()) {
    if (auto s = store_.setMeta("shard", shard); !s) return s.error();
    // What merge joins: problem parts (--problems-only) or trial parts.
    if (auto s = store_.setMeta("role", options_.problemsOnly ? "problems" : "trials"); !s) return s.error();
  }
  if (!options_.resume && runs.value() > 0) {
    return Error{store_.path().string() + ": the database already holds " + std::to_string(runs.value()) +
                 " runs; pass --resume to continue it, --force to start over, or choose another --out"};
  }
  if (stored.value()) return {};
  std::vector<std::pair<std::string, std::string>> meta = {
      {"config_yaml", resolved_},
      {"voxbench_version", VOXBENCH_VERSION},
      {"ompl_version", omplVersion()},
      {"hostname", hostName()},
      {"cpuinfo", cpuInfo()},
      {"started", nowIso()},
      {"map", map_.source().string()},
      {"map_repair", map_.stats().innerRepaired ? "update_inner_occupancy" : "none"},
      {"isolation", config_.isolation == config::Isolation::Process ? "process" : "none"}};
  meta.insert(meta.end(), identity.begin(), identity.end());
  for (const auto& [k, v] : meta) {
    if (auto s = store_.setMeta(k, v); !s) return s.error();
  }
  return {};
}

// "" when the stored identity matches `identity`; otherwise what differs, for the user.
Result<std::string> ExperimentRunner::identityDifference(
    const std::vector<std::pair<std::string, std::string>>& identity) {
  std::vector<std::string> differences;
  for (const auto& [key, now] : identity) {
    auto was = store_.meta(key);
    if (!was) return was.error();
    if (!was.value()) {
      // A database from before this key existed: its config_yaml is all there is to compare.
      if (key != "experiment") continue;
      auto yaml = store_.meta("config_yaml");
      if (!yaml) return yaml.error();
      if (yaml.value() && *yaml.value() != resolved_) differences.push_back("its configuration differs");
      continue;
    }
    if (*was.value() == now) continue;
    if (key == "experiment") {
      differences.push_back(describeYamlDifference(*was.value(), now));
    } else if (key == "map_hash") {
      auto size = store_.meta("map_size");
      differences.push_back("the map " + map_.source().string() +
                            ": content changed since this database was started (hash " + *was.value() + ", " +
                            (size && size.value() ? *size.value() : std::string("?")) + " bytes; now hash " +
                            now + ")");
    } else if (key == "collision_checker") {
      differences.push_back("collision_checker: " + *was.value() + " in the database, " + now + " now");
    }
  }
  std::string out;
  for (const auto& d : differences) out += (out.empty() ? "" : "; ") + d;
  return out;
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
