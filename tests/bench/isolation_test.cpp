// Isolation: a benchmark whose planners segfault, abort, hang or exhaust memory completes, records
// each failure with the right status and keeps every other run; CForest and APS plan race-free
// in-process with both collision checkers.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/mman.h>

#include <cstring>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <ompl/util/Console.h>

#include "../support/wall_world.hpp"
#include "voxbench/bench/debug_planner.hpp"
#include "voxbench/bench/experiment.hpp"
#include "voxbench/bench/export.hpp"
#include "voxbench/bench/store.hpp"
#include "voxbench/bench/trial.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench {
namespace {
namespace fs = std::filesystem;
using bench::RunStatus;

class IsolationTest : public testing::WallWorld {
 protected:
  static void SetUpTestSuite() {
    bench::registerDebugPlanners();
    WallWorld::SetUpTestSuite();
  }

  // A small config on the wall map (see tests/support/synthetic_map.hpp), plus `extra` YAML.
  static config::BenchmarkConfig parse(const std::string& planners, const std::string& extra) {
    const std::string text =
        "octomap_file: " + mapPath_->string() + "\n" + "selected_planners: [" + planners +
        "]\n"
        "state_spaces: [SE2]\n"
        "state_space_bounds: {minx: -9, maxx: 9, miny: -9, maxy: 9, minz: 0.5, maxz: 1.5, "
        "minyaw: -3.14, maxyaw: 3.14}\n"
        "robot_body_dimens: {x: 1.0, y: 0.6, z: 0.4}\n"
        "robot_z: 1.0\n"
        "min_euclidean_dist_start_to_goal: 8\n"
        "epochs: 1\n"
        "seed: 42\n"
        "solvability_check: {planner: RRTstar, time: 0.5}\n"
        "ground_truth: {planner: RRTstar, time: 0.5}\n" +
        extra;
    auto c = config::parseConfig(text, "isolation.yaml", dir_->path());
    EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().describe());
    return c.ok() ? c.value() : config::BenchmarkConfig{};
  }
};

// The memory column is what the run allocated, not the child's peak against the parent's: here the
// parent holds 64 MB of shared memory a child does not count, and the planner allocates 48 MB.
TEST_F(IsolationTest, TheMemoryColumnIsWhatTheRunItselfAllocated) {
  constexpr std::size_t kParentBytes = 64u << 20;
  void* shared = ::mmap(nullptr, kParentBytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(shared, MAP_FAILED);
  std::memset(shared, 1, kParentBytes);
  auto measure = [&](int allocateMb) {
    const auto cfg = parse("DebugFaultPlanner", "planner_params: {DebugFaultPlanner: {allocate_mb: " +
                                                    std::to_string(allocateMb) + "}}\nisolation: process\n");
    auto checker = collision::makeChecker("fcl", *map_, cfg.robotBody);
    EXPECT_TRUE(checker.ok());
    bench::TrialSpec spec;
    spec.config = &cfg;
    spec.checker = checker.value().get();
    spec.mapResolution = map_->resolution();
    spec.planner = "DebugFaultPlanner";
    spec.timeLimit = 1.0;
    spec.start = {5, -5, 1.0, 0, 0, 0};
    spec.goal = {5, 5, 1.0, 0, 0, 0};
    const bench::RunRecord r = bench::executeTrial(spec);
    EXPECT_EQ(r.status, RunStatus::ExactSolution) << r.failure;
    return r.memoryMb;
  };
  const double big = measure(48), none = measure(0);
  ::munmap(shared, kParentBytes);
  EXPECT_GT(big, 44.0);
  EXPECT_LT(big, 64.0);
  EXPECT_LT(none, 6.0);
}

// A child's stderr goes with its run, not to the terminal: the failure names the assertion.
TEST_F(IsolationTest, AChildsStderrIsCapturedAndItsAssertionNamedInTheFailure) {
  const auto cfg = parse("DebugAssert", "isolation: process\n");
  auto checker = collision::makeChecker("fcl", *map_, cfg.robotBody);
  ASSERT_TRUE(checker.ok());
  bench::TrialSpec spec;
  spec.config = &cfg;
  spec.checker = checker.value().get();
  spec.mapResolution = map_->resolution();
  spec.planner = "DebugAssert";
  spec.timeLimit = 1.0;
  spec.start = {5, -5, 1.0, 0, 0, 0};
  spec.goal = {5, 5, 1.0, 0, 0, 0};
  ::testing::internal::CaptureStderr();
  const bench::RunRecord r = bench::executeTrial(spec);
  const std::string terminal = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(r.status, RunStatus::Crash);
  EXPECT_EQ(r.failure.rfind("SIGABRT: debug_planner.cpp:", 0), 0u) << r.failure;
  EXPECT_NE(r.failure.find(" assertion"), std::string::npos) << r.failure;
  EXPECT_NE(r.stderrText.find("Assertion `"), std::string::npos) << r.stderrText;
  EXPECT_EQ(terminal.find("Assertion"), std::string::npos) << "printed raw: " << terminal;
}

// Rows of a query against the database at `db`, each row its columns joined by '|'.
std::vector<std::string> queryRows(const fs::path& db, const std::string& sql) {
  std::vector<std::string> rows;
  sqlite3* h = nullptr;
  sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr) == SQLITE_OK) {
    while (sqlite3_step(s) == SQLITE_ROW) {
      std::string row;
      for (int c = 0; c < sqlite3_column_count(s); ++c) {
        const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(s, c));
        if (c > 0) row += '|';
        row += text ? text : "";
      }
      rows.push_back(row);
    }
  }
  sqlite3_finalize(s);
  sqlite3_close(h);
  return rows;
}

TEST_F(IsolationTest, ABenchmarkWithCrashingHangingAndMemoryHungryPlannersRecordsEachAndKeepsEveryOtherRun) {
  // The faulty planners sit between two real ones; DebugFaultPlanner gets its fault by parameter.
  const auto cfg =
      parse("RRTstar, DebugSegfault, DebugFaultPlanner, DebugAbort, DebugHang, DebugOom, PRMstar",
            "planner_params: {DebugFaultPlanner: {fault: segfault}}\n"
            "planner_timeout: 0.2\n"
            "batch_size: 2\n"
            "max_memory: 256\n"
            "isolation_grace: 0.5\n"
            "isolation: process\n");
  auto checker = collision::makeChecker("fcl", *map_, cfg.robotBody);
  ASSERT_TRUE(checker.ok());
  const fs::path db = *dir_ / "faults.db";
  auto store = bench::ResultStore::open(db);
  ASSERT_TRUE(store.ok()) << store.error().describe();
  bench::ExperimentOptions opt;
  opt.progress = nullptr;
  auto summary = bench::runExperiment(cfg, *map_, *checker.value(), store.value(), opt);
  ASSERT_TRUE(summary.ok()) << summary.error().describe();
  EXPECT_EQ(summary->runsDone, 14) << "7 planners x 2 runs, none lost";

  auto runs = store->runs();
  ASSERT_TRUE(runs.ok());
  ASSERT_EQ(runs->size(), 14u);
  std::map<std::string, int> count;
  for (const auto& stored : runs.value()) {
    const bench::RunRecord& r = stored.record;
    ++count[r.planner];
    SCOPED_TRACE(r.planner + " run " + std::to_string(r.runIndex) + ": " +
                 std::string(bench::statusName(r.status)) + " (" + r.failure + ")");
    if (r.planner == "RRTstar" || r.planner == "PRMstar") {
      EXPECT_EQ(r.status, RunStatus::ExactSolution);
      EXPECT_TRUE(r.solved);
      EXPECT_FALSE(r.path.empty());
    } else if (r.planner == "DebugSegfault" || r.planner == "DebugFaultPlanner") {
      EXPECT_EQ(r.status, RunStatus::Crash);
      EXPECT_EQ(r.failure, "SIGSEGV");
    } else if (r.planner == "DebugAbort") {
      EXPECT_EQ(r.status, RunStatus::Crash);
      EXPECT_EQ(r.failure, "SIGABRT");
    } else if (r.planner == "DebugHang") {
      EXPECT_EQ(r.status, RunStatus::Abort);
      EXPECT_NE(r.failure.find("wall-clock limit"), std::string::npos);
      EXPECT_GE(r.wallTime, 0.7 - 0.05) << "killed at planner_timeout + isolation_grace";
      EXPECT_LT(r.wallTime, 3.0);
    } else if (r.planner == "DebugOom") {
      EXPECT_EQ(r.status, RunStatus::OutOfMemory);
      EXPECT_NE(r.failure.find("out of memory (max_memory 256 MB)"), std::string::npos);
    } else {
      ADD_FAILURE() << "unexpected planner";
    }
    EXPECT_FALSE(r.solved && r.status != RunStatus::ExactSolution);
  }
  for (const char* name :
       {"RRTstar", "DebugSegfault", "DebugFaultPlanner", "DebugAbort", "DebugHang", "DebugOom", "PRMstar"}) {
    EXPECT_EQ(count[name], 2) << name;
  }

  // The summary names each failing planner with its count, and no real planner.
  const std::string text = bench::formatSummary(summary.value());
  EXPECT_NE(text.find("planners that crashed or hung:"), std::string::npos) << text;
  for (const char* line :
       {"SE2 DebugSegfault: SIGSEGV x2", "SE2 DebugFaultPlanner: SIGSEGV x2", "SE2 DebugAbort: SIGABRT x2",
        "SE2 DebugHang: hung (killed at the time limit) x2", "SE2 DebugOom: out of memory x2"}) {
    EXPECT_NE(text.find(line), std::string::npos) << "missing \"" << line << "\" in\n" << text;
  }
  EXPECT_EQ(text.find("SE2 RRTstar:"), std::string::npos) << text;
  EXPECT_EQ(text.find("SE2 PRMstar:"), std::string::npos) << text;
  const auto& se2 = summary->bySpace.at("SE2");
  EXPECT_EQ(se2.at("DebugHang").abort, 2);
  EXPECT_EQ(se2.at("DebugOom").outOfMemory, 2);
  EXPECT_EQ(se2.at("DebugAbort").crash, 2);
  EXPECT_EQ(se2.at("RRTstar").exact, 2);
  EXPECT_EQ(se2.at("PRMstar").exact, 2);

  // The OMPL .log carries them as OMPL's Crash (7) and Abort (8), through OMPL's own parser.
  auto logs = bench::exportOmplLog(store.value(), *dir_ / "faults.log");
  ASSERT_TRUE(logs.ok()) << logs.error().describe();
  ASSERT_EQ(logs->size(), 1u);
  const fs::path parsed = *dir_ / "faults_parsed.db";
  const std::string cmd = "/usr/bin/ompl_benchmark_statistics " + logs->front().string() + " -d " +
                          parsed.string() + " > " + (*dir_ / "parse.out").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "ompl_benchmark_statistics failed to parse the log";
  const auto statuses = queryRows(parsed,
                                  "SELECT p.name, r.status, count(*) FROM runs r JOIN plannerConfigs p ON "
                                  "p.id = r.plannerid GROUP BY p.name, r.status ORDER BY p.name");
  const std::vector<std::string> expected = {"DebugAbort|7|2", "DebugFaultPlanner|7|2", "DebugHang|8|2",
                                             "DebugOom|7|2",   "DebugSegfault|7|2",     "PRMstar|6|2",
                                             "RRTstar|6|2"};
  EXPECT_EQ(statuses, expected);

  // The CSV has the failure text.
  const fs::path csv = *dir_ / "faults.csv";
  ASSERT_TRUE(bench::exportCsv(store.value(), csv).ok());
  std::ifstream in(csv);
  std::stringstream all;
  all << in.rdbuf();
  for (const char* failure :
       {"SIGSEGV", "SIGABRT", "wall-clock limit", "out of memory (max_memory 256 MB)"}) {
    EXPECT_NE(all.str().find(failure), std::string::npos) << failure;
  }
}

TEST_F(IsolationTest, AnUnknownFaultIsAParameterError) {
  const auto cfg = parse("DebugFaultPlanner",
                         "planner_params: {DebugFaultPlanner: {fault: explode}}\n"
                         "planner_timeout: 0.2\nbatch_size: 1\n");
  auto checker = collision::makeChecker("fcl", *map_, cfg.robotBody);
  ASSERT_TRUE(checker.ok());
  auto settings = bench::resolvePlannerSettings(cfg, *map_, *checker.value());
  ASSERT_FALSE(settings.ok());
  ASSERT_FALSE(settings.error().details.empty());
  EXPECT_NE(settings.error().details.front().find("invalid value 'explode'"), std::string::npos)
      << settings.error().details.front();
}

TEST_F(IsolationTest, TheNoFaultPlannerReturnsTheStraightPathOrTimesOut) {
  const auto cfg = parse("DebugFaultPlanner", "planner_timeout: 0.2\nbatch_size: 1\nisolation: none\n");
  auto checker = collision::makeChecker("fcl", *map_, cfg.robotBody);
  ASSERT_TRUE(checker.ok());
  // Same side of the wall: the straight line is free.
  bench::TrialSpec spec =
      trial(cfg, *checker.value(), "DebugFaultPlanner", 0.2, {-5, -5, 1, 0, 0, 0}, {-5, 5, 1, 0, 0, 0});
  const bench::RunRecord free = bench::runTrial(spec);
  EXPECT_EQ(free.status, RunStatus::ExactSolution);
  ASSERT_EQ(free.path.size(), 2u);
  EXPECT_NEAR(free.metricLength, 10.0, 1e-9);
  spec.goal = {5, -5, 1, 0, 0, 0};  // through the wall
  const bench::RunRecord blocked = bench::runTrial(spec);
  EXPECT_EQ(blocked.status, RunStatus::Timeout);
  EXPECT_FALSE(blocked.solved);
  EXPECT_GE(blocked.time, 0.2 - 0.01);
}

// CForest and APS plan in several threads that share the collision checker, the validity
// checker, the motion validator and (APS) voxbench's progress callback. Many in-process runs with
// both checkers must all finish with a solution; a data race would show as a crash here, and as
// a report under -fsanitize=thread.
TEST_F(IsolationTest, CForestAndApsWithFourInstancesPlanRaceFreeWithBothCheckers) {
  const auto cfg = parse("CForest, AnytimePathShortening",
                         "planner_timeout: 0.3\nbatch_size: 1\nparallel_instances: 4\nisolation: none\n");
  for (const char* kind : {"fcl", "voxel"}) {
    auto checker = collision::makeChecker(kind, *map_, cfg.robotBody);
    ASSERT_TRUE(checker.ok()) << checker.error().describe();
    for (const char* planner : {"CForest", "AnytimePathShortening"}) {
      for (int run = 0; run < 6; ++run) {
        // Around the wall's end at y = 6.
        bench::TrialSpec spec =
            trial(cfg, *checker.value(), planner, 0.3, {-3, 3, 1, 0, 0, 0}, {3, 3, 1, 0, 0, 0});
        spec.runIndex = run;
        const bench::RunRecord r = bench::runTrial(spec);
        SCOPED_TRACE(std::string(kind) + " " + planner + " run " + std::to_string(run));
        EXPECT_TRUE(r.solved) << bench::statusName(r.status) << " " << r.failure;
        EXPECT_EQ(r.status, RunStatus::ExactSolution);
        EXPECT_GT(r.metricLength, 6.0) << "the path goes around the wall";
        EXPECT_GT(r.collisionChecks, 0u);
        EXPECT_FALSE(r.progress.empty()) << "at least the final point";
      }
    }
  }
}

// Planners that add solutions with ProblemDefinition::addSolutionPath(path, approximate, ...)
// (APS, FMT*, DebugFaultPlanner) leave PlannerSolution::cost_ at its default, 0. The solution-set
// watcher in trial.cpp used to take that as the cost, record a 0 point and drop the real final
// point; it now reads `s.opt_ ? s.cost_.value() : s.length_`.
TEST_F(IsolationTest, TheLastProgressPointIsTheSolutionsCostForPlannersThatLeaveCostUnset) {
  const auto cfg = parse("DebugFaultPlanner, AnytimePathShortening",
                         "planner_timeout: 0.3\nbatch_size: 1\nparallel_instances: 2\nisolation: none\n");
  auto checker = collision::makeChecker("fcl", *map_, cfg.robotBody);
  ASSERT_TRUE(checker.ok());
  for (const char* planner : {"DebugFaultPlanner", "AnytimePathShortening"}) {
    const bench::RunRecord r = bench::runTrial(
        trial(cfg, *checker.value(), planner, 0.3, {-5, -5, 1, 0, 0, 0}, {-5, 5, 1, 0, 0, 0}));
    SCOPED_TRACE(planner);
    ASSERT_TRUE(r.exact);
    ASSERT_FALSE(r.progress.empty());
    EXPECT_NEAR(r.progress.back().bestCost, r.bestCost, 1e-9) << "the final point is the solution's cost";
    for (const auto& p : r.progress) EXPECT_GT(p.bestCost, 0.0) << "at " << p.time << " s";
  }
}

}  // namespace
}  // namespace voxbench
