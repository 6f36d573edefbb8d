// Bench: seeded problem generation, process isolation, the results store, the experiment end
// to end with resume, and the OMPL .log round trip through ompl_benchmark_statistics.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "../support/wall_world.hpp"
#include "voxbench/bench/experiment.hpp"
#include "voxbench/bench/export.hpp"
#include "voxbench/bench/isolate.hpp"
#include "voxbench/bench/records.hpp"
#include "voxbench/bench/run_columns.hpp"
#include "voxbench/bench/store.hpp"
#include "voxbench/bench/trial.hpp"
#include "voxbench/collision/fcl_checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench {
namespace {
namespace fs = std::filesystem;
using bench::RunStatus;

class BenchTest : public testing::WallWorld {
 protected:
  // A small config on the wall map; `extra` YAML lines ("key: value\n") override or add keys.
  static std::string yaml(const std::string& planners, const std::string& extra = "") {
    std::string base = baseYaml(planners);
    std::istringstream lines(extra);
    std::string line;
    while (std::getline(lines, line)) {
      const std::string key = line.substr(0, line.find(':') + 1);
      std::istringstream in(base);
      std::string kept, l;
      while (std::getline(in, l)) {
        if (l.rfind(key, 0) != 0) kept += l + "\n";
      }
      base = kept + line + "\n";
    }
    return base;
  }
  static std::string baseYaml(const std::string& planners) {
    return "octomap_file: " + mapPath_->string() + "\n" + "selected_planners: [" + planners + "]\n" +
           "state_spaces: [SE2]\n"
           "planner_timeout: 0.2\n"
           "state_space_bounds: {minx: -9, maxx: 9, miny: -9, maxy: 9, minz: 0.5, maxz: 1.5, minyaw: -3.14, "
           "maxyaw: 3.14}\n"
           "robot_body_dimens: {x: 1.0, y: 0.6, z: 0.4}\n"
           "robot_z: 1.0\n"
           "min_euclidean_dist_start_to_goal: 8\n"
           "epochs: 1\n"
           "batch_size: 2\n"
           "seed: 42\n"
           "solvability_check: {planner: RRTstar, time: 0.5}\n"
           "ground_truth: {planner: RRTstar, time: 1.0}\n";
  }
  static config::BenchmarkConfig parse(const std::string& text) {
    auto c = config::parseConfig(text, "test.yaml", dir_->path());
    EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().describe());
    return c.ok() ? c.value() : config::BenchmarkConfig{};
  }
};

// Counts rows of `sql` in the database at `db`.
long long countRows(const fs::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  long long n = -1;
  if (sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr) == SQLITE_OK && sqlite3_step(s) == SQLITE_ROW) {
    n = sqlite3_column_int64(s, 0);
  }
  sqlite3_finalize(s);
  sqlite3_close(h);
  return n;
}

TEST_F(BenchTest, ProblemGenerationIsIdenticalForTheSameSeedAndDiffersForAnother) {
  const auto cfg = parse(yaml("RRTstar"));
  collision::FclChecker checker(*map_, cfg.robotBody);
  auto sample = [&](std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    auto c = bench::sampleCandidate(cfg, checker, config::SpaceType::SE2, rng);
    EXPECT_TRUE(c.ok());
    return c.value();
  };
  const auto a = sample(bench::problemSeed(cfg, config::SpaceType::SE2, 0));
  const auto b = sample(bench::problemSeed(cfg, config::SpaceType::SE2, 0));
  const auto c = sample(bench::problemSeed(cfg, config::SpaceType::SE2, 1));
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  EXPECT_NE(a.first, c.first);
  for (const auto& p : {a.first, a.second}) {
    EXPECT_FALSE(checker.collides(p));
    EXPECT_DOUBLE_EQ(p.z, 1.0) << "planar spaces sample at robot_z";
  }
  EXPECT_GE(std::hypot(a.first.x - a.second.x, a.first.y - a.second.y), 8.0);
  EXPECT_NE(bench::runSeed(cfg, config::SpaceType::SE2, 0, "RRTstar", 0),
            bench::runSeed(cfg, config::SpaceType::SE2, 0, "RRTstar", 1));
}

TEST_F(BenchTest, AStartThatCannotBeSampledIsAClearError) {
  // Bounds entirely inside the wall.
  auto cfg = parse(yaml("RRTstar", "max_sample_attempts: 500\n"));
  cfg.bounds.minx = -0.1;
  cfg.bounds.maxx = 0.1;
  cfg.bounds.miny = -5;
  cfg.bounds.maxy = 0;
  collision::FclChecker checker(*map_, cfg.robotBody);
  std::mt19937_64 rng(1);
  auto c = bench::sampleCandidate(cfg, checker, config::SpaceType::SE2, rng);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("no valid start found in 500 samples"), std::string::npos)
      << c.error().message;
  EXPECT_NE(c.error().message.find("inside obstacles"), std::string::npos);
}

TEST(Isolation, ASegfaultInTheChildIsACrashWithTheSignalName) {
  const auto o = bench::runInChild(
      []() -> std::string {
        std::raise(SIGSEGV);
        return "never";
      },
      {5.0, 0.0});
  EXPECT_EQ(o.kind, bench::ChildOutcome::Kind::Crash);
  EXPECT_EQ(o.message, "SIGSEGV");
}

TEST(Isolation, AnAbortInTheChildIsACrash) {
  const auto o = bench::runInChild([]() -> std::string { std::abort(); }, {5.0, 0.0});
  EXPECT_EQ(o.kind, bench::ChildOutcome::Kind::Crash);
  EXPECT_EQ(o.message, "SIGABRT");
}

TEST(Isolation, AnEndlessLoopIsKilledAtTheWallClockLimit) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto o = bench::runInChild(
      []() -> std::string {
        volatile bool forever = true;
        while (forever) {
        }
        return "";
      },
      {0.3, 0.0});
  EXPECT_EQ(o.kind, bench::ChildOutcome::Kind::Timeout);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}

TEST(Isolation, UnboundedAllocationIsOutOfMemoryUnderTheCap) {
  const auto o = bench::runInChild(
      []() -> std::string {
        std::vector<std::unique_ptr<char[]>> hog;
        for (;;) {
          hog.emplace_back(new char[1 << 20]);
          hog.back()[0] = 1;
        }
      },
      {20.0, 64.0});
  EXPECT_EQ(o.kind, bench::ChildOutcome::Kind::OutOfMemory) << o.message;
}

TEST(Isolation, TheChildsResultComesBackWhole) {
  const std::string big(3 << 20, 'x');  // larger than a pipe buffer
  const auto o = bench::runInChild([&] { return big; }, {10.0, 0.0});
  ASSERT_EQ(o.kind, bench::ChildOutcome::Kind::Ok);
  EXPECT_EQ(o.payload, big);
  const auto e =
      bench::runInChild([]() -> std::string { throw std::runtime_error("bad thing"); }, {5.0, 0.0});
  EXPECT_EQ(e.kind, bench::ChildOutcome::Kind::Error);
  EXPECT_EQ(e.message, "bad thing");
}

TEST_F(BenchTest, ARunRecordRoundTripsThroughTheStore) {
  auto store = bench::ResultStore::open(*dir_ / "roundtrip.db");
  ASSERT_TRUE(store.ok()) << store.error().describe();
  bench::ExperimentRow e;
  e.name = "SE2";
  auto exp = store->ensureExperiment(e);
  ASSERT_TRUE(exp.ok());
  EXPECT_EQ(store->ensureExperiment(e).value(), exp.value()) << "found, not duplicated";
  auto pid = store->ensurePlanner("RRTstar", "range = 0\n");
  ASSERT_TRUE(pid.ok());
  bench::Problem p;
  p.space = "SE2";
  p.start = {1, 2, 1, 0, 0, 0.5};
  p.goal = {5, 6, 1, 0, 0, -0.5};
  p.gtMetricLength = 6.0;
  p.gtPath = {p.start, p.goal};
  ASSERT_TRUE(store->insertProblem(exp.value(), p).ok());
  bench::RunRecord r;
  r.planner = "RRTstar";
  r.space = "SE2";
  r.problemIndex = 0;
  r.runIndex = 1;
  r.seed = 123456789012345ull;
  r.status = RunStatus::ExactSolution;
  r.solved = r.exact = true;
  r.time = 0.5;
  r.length = 6.5;
  r.metricLength = 6.1;
  r.normalizedLength = 101.6;
  r.smoothness = 0.25;
  r.graphStates = 321;
  r.iterations = -1;
  r.collisionChecks = 9999;
  r.pathStates = 2;
  r.timeToFirstSolution = std::nan("");
  r.progress = {{0.1, 7.0}, {0.3, 6.5}};
  r.path = {p.start, p.goal};
  ASSERT_TRUE(store->insertRun(exp.value(), pid.value(), p.id, r).ok());
  EXPECT_TRUE(store->hasRun(exp.value(), pid.value(), 0, 1).value());
  EXPECT_FALSE(store->hasRun(exp.value(), pid.value(), 0, 0).value());
  EXPECT_FALSE(store->insertRun(exp.value(), pid.value(), p.id, r).ok()) << "a run key is stored once";
  auto runs = store->runs();
  ASSERT_TRUE(runs.ok());
  ASSERT_EQ(runs->size(), 1u);
  const bench::RunRecord& back = runs->front().record;
  EXPECT_EQ(back.planner, "RRTstar");
  EXPECT_EQ(back.seed, r.seed);
  EXPECT_EQ(back.status, RunStatus::ExactSolution);
  EXPECT_TRUE(back.exact);
  EXPECT_DOUBLE_EQ(back.normalizedLength, 101.6);
  EXPECT_EQ(back.graphStates, 321);
  EXPECT_EQ(back.iterations, -1) << "not reported stays not reported";
  EXPECT_TRUE(std::isnan(back.timeToFirstSolution));
  EXPECT_EQ(back.collisionChecks, 9999u);
  ASSERT_EQ(back.progress.size(), 2u);
  EXPECT_DOUBLE_EQ(back.progress[1].bestCost, 6.5);
  ASSERT_EQ(back.path.size(), 2u);
  EXPECT_EQ(back.path[1], p.goal);
  auto found = store->findProblem("SE2", 0);
  ASSERT_TRUE(found.ok() && found.value());
  EXPECT_EQ(found.value()->goal, p.goal);
  EXPECT_EQ(found.value()->gtPath.size(), 2u);
  // The refused insert rolled its transaction back: the next write begins one of its own.
  r.runIndex = 0;
  ASSERT_TRUE(store->insertRun(exp.value(), pid.value(), p.id, r).ok());
  EXPECT_EQ(store->runCount().value(), 2u);
}

TEST_F(BenchTest, TheChildsWireFormatAndTheStoreKeepTheSameFieldsOfARunAndAProblem) {
  auto store = bench::ResultStore::open(*dir_ / "fields.db");
  ASSERT_TRUE(store.ok()) << store.error().describe();
  bench::ExperimentRow e;
  e.name = "REEDS";
  auto exp = store->ensureExperiment(e);
  auto pid = store->ensurePlanner("BITstar", "");
  ASSERT_TRUE(exp.ok() && pid.ok());
  bench::Problem p;
  p.space = "REEDS";
  p.index = 3;
  p.seed = 77;
  p.attempts = 2;
  p.start = {1, 2, 3, 0.1, 0.2, 0.3};
  p.goal = {4, 5, 6, 0.4, 0.5, 0.6};
  p.gtPlanner = "RRTstar";
  p.gtTime = 30;
  p.gtStatus = RunStatus::ExactSolution;
  p.gtLength = 12.5;
  p.gtMetricLength = 11.5;
  p.gtSmoothness = 0.125;
  p.gtPath = {p.start, p.goal};
  p.gtRawPath = {p.start, {2, 3, 4, 0.1, 0.2, 0.3}, p.goal};
  ASSERT_TRUE(store->insertProblem(exp.value(), p).ok());
  const bench::Problem q = store->findProblem("REEDS", 3).value().value();
  EXPECT_EQ(q.id, p.id);
  EXPECT_EQ(q.seed, p.seed);
  EXPECT_EQ(q.attempts, p.attempts);
  EXPECT_EQ(q.start, p.start);
  EXPECT_EQ(q.goal, p.goal);
  EXPECT_EQ(q.gtPlanner, p.gtPlanner);
  EXPECT_EQ(q.gtTime, p.gtTime);
  EXPECT_EQ(q.gtStatus, p.gtStatus);
  EXPECT_EQ(q.gtLength, p.gtLength);
  EXPECT_EQ(q.gtMetricLength, p.gtMetricLength);
  EXPECT_EQ(q.gtSmoothness, p.gtSmoothness);
  EXPECT_EQ(q.gtPath, p.gtPath);
  EXPECT_EQ(q.gtRawPath, p.gtRawPath);

  bench::RunRecord r;
  r.planner = "BITstar";
  r.space = "REEDS";
  r.problemIndex = 3;
  r.runIndex = 4;
  r.seed = 0xfedcba987654321ull;
  r.status = RunStatus::ApproximateSolution;
  r.solved = true;
  r.time = 1.25;
  r.wallTime = 1.5;
  r.memoryMb = 3.5;
  r.length = 9.75;
  r.smoothness = 0.5;
  r.metricLength = 9.5;
  r.interpolatedLength = 9.875;
  r.interpolatedSmoothness = 0.25;
  r.interpolatedMetricLength = 9.625;
  r.normalizedLength = std::nan("");
  r.goalDistance = 0.75;
  r.timeToFirstSolution = 0.125;
  r.bestCost = 9.75;
  r.pathStates = 5;
  r.interpolatedStates = 40;
  r.graphStates = 500;
  r.graphMotions = 900;
  r.iterations = 1234;
  r.collisionChecks = 123456789;
  r.failure = "none";
  r.progress = {{0.5, 10.0}, {1.0, 9.75}};
  r.path = {p.start, p.goal};
  r.interpolatedPath = {p.start, p.start, p.goal};
  ASSERT_TRUE(store->insertRun(exp.value(), pid.value(), p.id, r).ok());
  const bench::RunRecord stored = store->runs().value().front().record;
  const bench::RunRecord wire = bench::runFromJson(bench::toJson(r)).value();
  for (const bench::RunRecord* back : {&stored, &wire}) {
    SCOPED_TRACE(back == &stored ? "store" : "wire");
    for (const bench::RunColumn& c : bench::runColumns()) {
      EXPECT_EQ(c.value(*back), c.value(r)) << c.omplName;
    }
    EXPECT_EQ(back->planner, r.planner);
    EXPECT_EQ(back->space, r.space);
    EXPECT_EQ(back->seed, r.seed);
    EXPECT_EQ(back->failure, r.failure);
    EXPECT_FALSE(back->exact);
    ASSERT_EQ(back->progress.size(), 2u);
    EXPECT_EQ(back->progress[0].time, 0.5);
    EXPECT_EQ(back->progress[1].bestCost, 9.75);
    EXPECT_EQ(back->path, r.path);
    EXPECT_EQ(back->interpolatedPath, r.interpolatedPath);
  }
}

TEST_F(BenchTest, TheExperimentFillsTheDatabaseAndResumeAddsNothingTwice) {
  auto cfg = parse(yaml("RRTstar, PRMstar"));
  collision::FclChecker checker(*map_, cfg.robotBody);
  const fs::path db = *dir_ / "experiment.db";
  {
    auto store = bench::ResultStore::open(db);
    ASSERT_TRUE(store.ok());
    bench::ExperimentOptions opt;
    opt.progress = nullptr;
    auto s = bench::runExperiment(cfg, *map_, checker, store.value(), opt);
    ASSERT_TRUE(s.ok()) << s.error().describe();
    EXPECT_EQ(s->runsDone, 4);
    EXPECT_EQ(s->problemsGenerated, 1);
    auto runs = store->runs();
    ASSERT_TRUE(runs.ok());
    ASSERT_EQ(runs->size(), 4u);
    for (const auto& r : runs.value()) {
      EXPECT_TRUE(r.record.solved) << r.record.planner;
      EXPECT_EQ(r.record.interpolatedPath.size(),
                static_cast<std::size_t>(std::max<long long>(120, r.record.pathStates)))
          << "the dense path is stored for renderers";
      EXPECT_EQ(r.record.interpolatedPath.front(), r.record.path.front());
      EXPECT_GT(r.record.normalizedLength, 50.0);
      EXPECT_GT(r.record.collisionChecks, 0u);
    }
    // Without --resume an existing database is refused, not appended to.
    auto again = bench::runExperiment(cfg, *map_, checker, store.value(), opt);
    ASSERT_FALSE(again.ok());
    EXPECT_NE(again.error().message.find("--resume"), std::string::npos);
    opt.resume = true;
    auto resumed = bench::runExperiment(cfg, *map_, checker, store.value(), opt);
    ASSERT_TRUE(resumed.ok()) << resumed.error().describe();
    EXPECT_EQ(resumed->runsDone, 0);
    EXPECT_EQ(resumed->runsSkipped, 4);
    EXPECT_EQ(store->runCount().value(), 4u);
    // Planner Arena's tables and views are there.
    EXPECT_EQ(countRows(db, "SELECT count(*) FROM bestPlannerConfigs"), 2);
    EXPECT_EQ(countRows(db, "SELECT count(*) FROM bestPlannerConfigsPerExperiment"), 2);
    EXPECT_EQ(countRows(db, "SELECT count(*) FROM enums WHERE name = 'status'"), 10);
    EXPECT_EQ(countRows(db, "SELECT count(*) FROM progress"),
              countRows(db, "SELECT count(*) FROM progress WHERE best_cost > 0"));
    auto meta = store->meta("config_yaml");
    ASSERT_TRUE(meta.ok() && meta.value());
    EXPECT_EQ(*meta.value(), config::toYaml(cfg)) << "the resolved config is stored";
  }
  // A different configuration is refused on resume.
  auto other = parse(yaml("RRTstar, PRMstar", "planner_timeout: 0.3\n"));
  auto store = bench::ResultStore::open(db);
  bench::ExperimentOptions opt;
  opt.progress = nullptr;
  opt.resume = true;
  auto refused = bench::runExperiment(other, *map_, checker, store.value(), opt);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("another experiment (planner_timeout: 0.2"), std::string::npos)
      << refused.error().message;
}

TEST_F(BenchTest, RunsAreReproducibleFromTheirRecordedSeed) {
  // Two isolated runs with the same seed draw the same samples: FMT* (a fixed number of
  // samples, no time-dependence) must return the same path.
  auto cfg = parse(yaml("FMT"));
  collision::FclChecker checker(*map_, cfg.robotBody);
  std::vector<std::vector<core::Pose>> paths;
  for (int i = 0; i < 2; ++i) {
    const fs::path db = *dir_ / ("repro" + std::to_string(i) + ".db");
    auto store = bench::ResultStore::open(db);
    bench::ExperimentOptions opt;
    opt.progress = nullptr;
    ASSERT_TRUE(bench::runExperiment(cfg, *map_, checker, store.value(), opt).ok());
    auto runs = store->runs();
    ASSERT_TRUE(runs.ok());
    ASSERT_EQ(runs->size(), 2u);
    paths.push_back(runs->front().record.path);
  }
  ASSERT_FALSE(paths[0].empty());
  EXPECT_EQ(paths[0], paths[1]);
}

TEST_F(BenchTest, ProgressIsRecordedRaceFreeForBitStarAndForPlannersWithoutCallbacks) {
  // BIT*'s progress properties race with a sampling thread in OMPL's Benchmark; voxbench records
  // progress from the intermediate-solution callback and the mutex-guarded solution set only.
  auto cfg = parse(yaml("BITstar"));
  collision::FclChecker checker(*map_, cfg.robotBody);
  for (const char* planner : {"BITstar", "PRMstar", "AITstar"}) {
    for (int i = 0; i < 4; ++i) {
      // Around the wall, through the gap.
      const bench::RunRecord r =
          bench::runTrial(trial(cfg, checker, planner, 0.3, {-6, -6, 1.0, 0, 0, 0}, {6, 8, 1.0, 0, 0, 0}));
      ASSERT_TRUE(r.exact) << planner << " " << bench::statusName(r.status);
      ASSERT_FALSE(r.progress.empty()) << planner;
      for (std::size_t k = 1; k < r.progress.size(); ++k) {
        EXPECT_LE(r.progress[k - 1].time, r.progress[k].time);
        EXPECT_LT(r.progress[k].bestCost, r.progress[k - 1].bestCost) << "only improvements are kept";
      }
      EXPECT_NEAR(r.progress.back().bestCost, r.bestCost, 1e-6) << "ends at the returned solution";
      EXPECT_GE(r.timeToFirstSolution, 0.0);
      EXPECT_LE(r.timeToFirstSolution, r.time + 0.05) << planner;
    }
  }
}

// Runs the CLI with `--jobs jobs`, kills it with SIGKILL after a few committed runs, resumes it, and
// checks that nothing was lost or stored twice.
void killThenResume(const fs::path& cfgPath, const fs::path& db, const std::string& jobs) {
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::freopen("/dev/null", "w", stdout);
    ::freopen("/dev/null", "w", stderr);
    ::execl(VOXBENCH_BINARY, VOXBENCH_BINARY, "run", cfgPath.c_str(), "--out", db.c_str(), "--quiet",
            "--jobs", jobs.c_str(), nullptr);
    ::_exit(127);
  }
  // Wait until a few runs are committed, then kill the parent benchmark process outright.
  const auto t0 = std::chrono::steady_clock::now();
  long long before = 0;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (fs::exists(db)) before = countRows(db, "SELECT count(*) FROM runs");
    if (before >= 3) break;
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_GE(before, 3) << "the benchmark committed runs before the kill";
  const long long afterKill = countRows(db, "SELECT count(*) FROM runs");
  ASSERT_LT(afterKill, 12) << "killed before the end";
  ASSERT_GE(afterKill, before) << "nothing committed was lost";

  const std::string resume = std::string(VOXBENCH_BINARY) + " run " + cfgPath.string() + " --out " +
                             db.string() + " --resume --quiet --jobs " + jobs + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(resume.c_str()), 0);
  EXPECT_EQ(countRows(db, "SELECT count(*) FROM runs"), 12);
  EXPECT_EQ(countRows(db, "SELECT count(*) FROM (SELECT DISTINCT plannerid, problem, run FROM runs)"), 12);
  EXPECT_EQ(countRows(db, "SELECT count(*) FROM vb_problems"), 1);
  EXPECT_EQ(countRows(db, "SELECT count(*) FROM vb_paths"), 12);
}

TEST_F(BenchTest, KillMinus9DuringARunThenResumeLosesNothingAndDuplicatesNothing) {
  const fs::path cfgPath = *dir_ / "kill.yaml";
  std::ofstream(cfgPath) << yaml("RRTstar, PRMstar, BITstar", "batch_size: 4\n");
  killThenResume(cfgPath, *dir_ / "kill.db", "1");
}

TEST_F(BenchTest, KillMinus9DuringTwoParallelRunsThenResumeLosesNothingAndDuplicatesNothing) {
  const fs::path cfgPath = *dir_ / "kill2.yaml";
  std::ofstream(cfgPath) << yaml("RRTstar, PRMstar, BITstar", "batch_size: 4\n");
  killThenResume(cfgPath, *dir_ / "kill2.db", "2");
}

TEST_F(BenchTest, TheOmplLogRoundTripsThroughOmplBenchmarkStatistics) {
  auto cfg = parse(yaml("RRTstar, BITstar"));
  collision::FclChecker checker(*map_, cfg.robotBody);
  const fs::path db = *dir_ / "export.db";
  auto store = bench::ResultStore::open(db);
  bench::ExperimentOptions opt;
  opt.progress = nullptr;
  ASSERT_TRUE(bench::runExperiment(cfg, *map_, checker, store.value(), opt).ok());
  auto files = bench::exportOmplLog(store.value(), *dir_ / "export.log");
  ASSERT_TRUE(files.ok()) << files.error().describe();
  ASSERT_EQ(files->size(), 1u);
  const fs::path parsed = *dir_ / "parsed.db";
  const std::string cmd = "/usr/bin/ompl_benchmark_statistics " + files->front().string() + " -d " +
                          parsed.string() + " > " + (*dir_ / "parse.out").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "ompl_benchmark_statistics failed to parse the log";
  EXPECT_EQ(countRows(parsed, "SELECT count(*) FROM runs"), 4);
  EXPECT_EQ(countRows(parsed, "SELECT count(*) FROM plannerConfigs"), 2);
  EXPECT_EQ(countRows(parsed, "SELECT count(*) FROM experiments WHERE name = 'SE2'"), 1);
  EXPECT_EQ(countRows(parsed, "SELECT count(*) FROM enums WHERE name = 'status'"), 9);
  // The same runs: planner, status and solution length agree with ours, run by run.
  auto ours = store->runs();
  ASSERT_TRUE(ours.ok());
  sqlite3* h = nullptr;
  sqlite3_open_v2(parsed.c_str(), &h, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  ASSERT_EQ(
      sqlite3_prepare_v2(h,
                         "SELECT p.name, r.status, r.solution_length, r.normalized_length, r.problem, r.run "
                         "FROM runs r JOIN plannerConfigs p ON p.id = r.plannerid ORDER BY r.id",
                         -1, &s, nullptr),
      SQLITE_OK);
  std::size_t i = 0;
  while (sqlite3_step(s) == SQLITE_ROW) {
    std::string name = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    bool matched = false;
    for (const auto& r : ours.value()) {
      if (r.record.planner == name && r.record.problemIndex == sqlite3_column_int(s, 4) &&
          r.record.runIndex == sqlite3_column_int(s, 5)) {
        EXPECT_EQ(static_cast<int>(r.record.status), sqlite3_column_int(s, 1));
        EXPECT_NEAR(r.record.length, sqlite3_column_double(s, 2), 1e-9);
        EXPECT_NEAR(r.record.normalizedLength, sqlite3_column_double(s, 3), 1e-9);
        matched = true;
      }
    }
    EXPECT_TRUE(matched) << name;
    ++i;
  }
  sqlite3_finalize(s);
  sqlite3_close(h);
  EXPECT_EQ(i, 4u);
  EXPECT_GT(countRows(parsed, "SELECT count(*) FROM progress"), 0) << "progress was carried over";
}

}  // namespace
}  // namespace voxbench
