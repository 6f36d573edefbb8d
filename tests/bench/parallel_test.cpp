// Parallel trials (--jobs), problem sets shared across shards (--problems, --shard) and the merge
// of the shards' databases.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "../support/wall_world.hpp"
#include "voxbench/bench/experiment.hpp"
#include "voxbench/bench/isolate.hpp"
#include "voxbench/bench/merge.hpp"
#include "voxbench/bench/store.hpp"
#include "voxbench/collision/fcl_checker.hpp"
#include "voxbench/config/config.hpp"

namespace voxbench {
namespace {
namespace fs = std::filesystem;
using Key = std::tuple<std::string, std::string, int, int>;  // space, planner, problem, run

class ParallelTest : public testing::WallWorld {
 protected:
  static config::BenchmarkConfig config(const std::string& planners = "RRTstar, PRMstar", int epochs = 2,
                                        const std::string& extra = "") {
    const std::string text =
        "octomap_file: " + mapPath_->string() + "\nselected_planners: [" + planners +
        "]\n"
        "state_spaces: [SE2]\n"
        "planner_timeout: 0.1\n"
        "state_space_bounds: {minx: -9, maxx: 9, miny: -9, maxy: 9, minz: 0.5, maxz: 1.5, "
        "minyaw: -3.14, maxyaw: 3.14}\n"
        "robot_body_dimens: {x: 1.0, y: 0.6, z: 0.4}\n"
        "robot_z: 1.0\n"
        "min_euclidean_dist_start_to_goal: 8\n"
        "epochs: " +
        std::to_string(epochs) +
        "\n"
        "batch_size: 2\n"
        "seed: 42\n"
        "parallel_instances: 2\n"
        "solvability_check: {planner: RRTstar, time: 0.3}\n"
        "ground_truth: {planner: RRTstar, time: 0.3}\n" +
        extra;
    auto c = config::parseConfig(text, "parallel.yaml", dir_->path());
    EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().describe());
    return c.ok() ? c.value() : config::BenchmarkConfig{};
  }

  // Runs `cfg` into `db` with `options` (progress off); the error text, or "" on success.
  static std::string run(const config::BenchmarkConfig& cfg, const fs::path& db,
                         bench::ExperimentOptions options) {
    collision::FclChecker checker(*map_, cfg.robotBody);
    auto store = bench::ResultStore::open(db);
    if (!store) return store.error().describe();
    options.progress = nullptr;
    config::BenchmarkConfig c = cfg;
    c.resultsOutputFile = db;
    auto summary = bench::runExperiment(c, *map_, checker, store.value(), options);
    return summary ? "" : summary.error().describe();
  }

  static std::vector<bench::StoredRun> runsOf(const fs::path& db) {
    auto store = bench::ResultStore::openReadOnly(db);
    EXPECT_TRUE(store.ok());
    return store.ok() ? store->runs().value() : std::vector<bench::StoredRun>{};
  }
  static std::set<Key> keysOf(const fs::path& db) {
    std::set<Key> keys;
    for (const auto& r : runsOf(db)) {
      keys.insert({r.record.space, r.record.planner, r.record.problemIndex, r.record.runIndex});
    }
    return keys;
  }
  static std::set<Key> keysOf(const config::BenchmarkConfig& cfg) {
    std::set<Key> keys;
    for (const auto& t : bench::allTrials(cfg)) {
      keys.insert({std::string(config::spaceName(t.space)), t.planner, t.problem, t.run});
    }
    return keys;
  }
  static std::vector<bench::Problem> problemsOf(const fs::path& db) {
    auto store = bench::ResultStore::openReadOnly(db);
    EXPECT_TRUE(store.ok());
    return store.ok() ? store->problems().value() : std::vector<bench::Problem>{};
  }
};

TEST_F(ParallelTest, ShardsAreADeterministicBalancedSplitOfEveryTrial) {
  const auto cfg = config("RRTstar, PRMstar, CForest, BITstar", 3);
  const auto trials = bench::allTrials(cfg);
  ASSERT_EQ(trials.size(), 1u * 3 * 2 * 4);
  for (int n : {1, 2, 3, 5, 7}) {
    const auto shards = bench::assignShards(cfg, n);
    EXPECT_EQ(shards, bench::assignShards(cfg, n)) << "a function of (K, N) alone";
    ASSERT_EQ(shards.size(), trials.size());
    std::vector<double> load(static_cast<std::size_t>(n), 0.0);
    for (std::size_t i = 0; i < trials.size(); ++i) {
      ASSERT_GE(shards[i], 1);
      ASSERT_LE(shards[i], n);
      // CForest takes parallel_instances (2) cores, so it counts twice.
      load[static_cast<std::size_t>(shards[i] - 1)] += trials[i].planner == "CForest" ? 2.0 : 1.0;
    }
    const auto [lo, hi] = std::minmax_element(load.begin(), load.end());
    EXPECT_LE(*hi - *lo, 2.0) << n << " shards: balanced by expected core-seconds, within one trial";
  }
}

TEST_F(ParallelTest, TwoJobsRunEveryTrialOnceEachPinnedToItsOwnCore) {
  const auto cfg = config("RRTstar, PRMstar, CForest");
  const fs::path serial = *dir_ / "jobs1.db", parallel = *dir_ / "jobs2.db";
  ASSERT_EQ(run(cfg, serial, {}), "");
  bench::ExperimentOptions two;
  two.jobs = 2;
  ASSERT_EQ(run(cfg, parallel, two), "");
  EXPECT_EQ(keysOf(parallel), keysOf(cfg));
  EXPECT_EQ(keysOf(serial), keysOf(cfg));
  const auto allowed = bench::allowedCpus();
  for (const auto& r : runsOf(parallel)) {
    if (r.record.planner == "CForest" && allowed.size() >= 2) {
      EXPECT_EQ(r.record.cores, std::to_string(allowed[0]) + "," + std::to_string(allowed[1]))
          << "CForest takes min(parallel_instances, jobs) = 2 slots";
    } else {
      EXPECT_FALSE(r.record.cores.empty()) << "the cores of each run are stored";
      EXPECT_EQ(r.record.cores.find(','), std::string::npos);
    }
  }
  for (const auto& r : runsOf(serial)) EXPECT_EQ(r.record.cores, "") << "one job: not pinned";
  // The seeds are those of a serial run: the same trial keys carry the same seeds.
  std::map<Key, std::uint64_t> seeds;
  for (const auto& r : runsOf(serial))
    seeds[{r.record.space, r.record.planner, r.record.problemIndex, r.record.runIndex}] = r.record.seed;
  for (const auto& r : runsOf(parallel))
    EXPECT_EQ((seeds[{r.record.space, r.record.planner, r.record.problemIndex, r.record.runIndex}]),
              r.record.seed);
}

TEST_F(ParallelTest, ShardsOfOneProblemSetMergeIntoTheRunKeysOfOneRun) {
  const auto cfg = config();
  const fs::path problems = *dir_ / "problems.db";
  bench::ExperimentOptions make;
  make.problemsOnly = true;
  make.jobs = 2;
  ASSERT_EQ(run(cfg, problems, make), "");
  EXPECT_EQ(problemsOf(problems).size(), 2u);
  EXPECT_TRUE(runsOf(problems).empty()) << "--problems-only runs no planner";
  std::vector<fs::path> parts;
  for (int k = 1; k <= 3; ++k) {
    bench::ExperimentOptions shard;
    shard.problemsFrom = problems;
    shard.shard = {k, 3};
    parts.push_back(*dir_ / ("part-" + std::to_string(k) + ".db"));
    ASSERT_EQ(run(cfg, parts.back(), shard), "");
    EXPECT_EQ(problemsOf(parts.back()).size(), 2u) << "each part holds the whole problem set";
  }
  const fs::path all = *dir_ / "merged.db";
  auto report = bench::mergeDatabases(parts, all);
  ASSERT_TRUE(report.ok()) << report.error().describe();
  EXPECT_EQ(report->runs, 8);
  EXPECT_EQ(keysOf(all), keysOf(cfg));
  const auto merged = problemsOf(all), made = problemsOf(problems);
  ASSERT_EQ(merged.size(), made.size());
  for (std::size_t i = 0; i < made.size(); ++i) {
    EXPECT_EQ(merged[i].start, made[i].start);
    EXPECT_EQ(merged[i].gtPath, made[i].gtPath);
  }
  EXPECT_FALSE(fs::exists(all.string() + "-wal")) << "a self-contained file";
  // The bounds: each problem's lower bound as made with the problems, and the best of the parts'
  // best known paths (every run is in one part only).
  auto boundsOf = [](const fs::path& db) {
    std::map<int, bench::ProblemBounds> out;
    auto store = bench::ResultStore::openReadOnly(db);
    EXPECT_TRUE(store.ok());
    auto rows = store->bounds();
    EXPECT_TRUE(rows.ok());
    for (const auto& b : rows.value()) out[b.index] = b;
    return out;
  };
  const auto madeBounds = boundsOf(problems), mergedBounds = boundsOf(all);
  ASSERT_EQ(mergedBounds.size(), 2u);
  for (const auto& [index, b] : mergedBounds) {
    EXPECT_EQ(b.lower, madeBounds.at(index).lower);
    EXPECT_GT(b.lower, 0.0);
    double best = madeBounds.at(index).upper;
    // NaN where no path is valid (a time-limited ground truth may fail validation again, at
    // another lattice of states): a NaN never wins, as in updateBounds().
    for (const fs::path& part : parts) {
      const double u = boundsOf(part).at(index).upper;
      if (std::isfinite(u) && !(u >= best)) best = u;
    }
    EXPECT_EQ(b.upper, best) << "problem " << index;
    EXPECT_GE(b.upper, b.lower);
    EXPECT_FALSE(b.upperSource.empty());
  }

  // A missing shard is named, and nothing is written unless --allow-partial.
  const fs::path partial = *dir_ / "partial.db";
  auto refused = bench::mergeDatabases({parts[0], parts[2]}, partial);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("shard 2/3 (no part given)"), std::string::npos)
      << refused.error().message;
  EXPECT_FALSE(fs::exists(partial));
  auto allowed = bench::mergeDatabases({parts[0], parts[2]}, partial, {.allowPartial = true});
  ASSERT_TRUE(allowed.ok());
  EXPECT_LT(allowed->runs, 8);
  EXPECT_EQ(allowed->missing.size(), 1u);

  // Two parts of one shard, or a part given twice, are refused.
  const fs::path again = *dir_ / "part-1-again.db";
  fs::copy_file(parts[0], again);
  auto twice = bench::mergeDatabases({parts[0], again, parts[1], parts[2]}, *dir_ / "twice.db");
  ASSERT_FALSE(twice.ok());
  EXPECT_NE(twice.error().message.find("both hold shard 1/3"), std::string::npos) << twice.error().message;
}

TEST_F(ParallelTest, ProblemMakingShardedByProblemMergesIntoOneProblemsDatabase) {
  const auto cfg = config("RRTstar", 3);
  std::vector<fs::path> parts;
  for (int k = 1; k <= 2; ++k) {
    bench::ExperimentOptions make;
    make.problemsOnly = true;
    make.shard = {k, 2};
    parts.push_back(*dir_ / ("problems-part-" + std::to_string(k) + ".db"));
    ASSERT_EQ(run(cfg, parts.back(), make), "");
  }
  EXPECT_EQ(problemsOf(parts[0]).size(), 2u) << "problems 0 and 2 of 3";
  EXPECT_EQ(problemsOf(parts[1]).size(), 1u) << "problem 1";
  // One missing problem shard is named.
  auto refused = bench::mergeDatabases({parts[0]}, *dir_ / "problems-partial.db");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("shard 2/2 (no part given): 1 problem(s) missing: SE2 problem 1"),
            std::string::npos)
      << refused.error().message;
  const fs::path problems = *dir_ / "problems-merged.db";
  auto merged = bench::mergeDatabases(parts, problems);
  ASSERT_TRUE(merged.ok()) << merged.error().describe();
  EXPECT_EQ(merged->runs, 0);
  ASSERT_EQ(problemsOf(problems).size(), 3u);
  // The merged problems database serves trial runs like one made whole.
  bench::ExperimentOptions use;
  use.problemsFrom = problems;
  const fs::path results = *dir_ / "from-merged-problems.db";
  ASSERT_EQ(run(cfg, results, use), "");
  EXPECT_EQ(keysOf(results), keysOf(cfg));
  // A problems part and a trials part do not merge together.
  auto mixed = bench::mergeDatabases({parts[0], results}, *dir_ / "mixed.db");
  ASSERT_FALSE(mixed.ok());
  EXPECT_NE(mixed.error().message.find("merge each kind apart"), std::string::npos) << mixed.error().message;
}

TEST_F(ParallelTest, AProblemsDatabaseOfAnotherConfigOrAnotherShardInOneFileIsRefused) {
  const auto cfg = config();
  const fs::path problems = *dir_ / "problems-other.db";
  bench::ExperimentOptions make;
  make.problemsOnly = true;
  ASSERT_EQ(run(cfg, problems, make), "");
  // Other problem-making settings: refused, naming the setting.
  bench::ExperimentOptions use;
  use.problemsFrom = problems;
  const std::string other =
      run(config("RRTstar, PRMstar", 2, "goal_tolerance: 0.3\n"), *dir_ / "other.db", use);
  EXPECT_NE(other.find("goal_tolerance: 0.2"), std::string::npos) << other;
  // Other planners or run counts share the problem set.
  EXPECT_EQ(run(config("BITstar"), *dir_ / "bit.db", use), "");
  // Two shards into one file.
  use.shard = {1, 2};
  const fs::path part = *dir_ / "one-file.db";
  ASSERT_EQ(run(cfg, part, use), "");
  use.shard = {2, 2};
  use.resume = true;
  const std::string second = run(cfg, part, use);
  EXPECT_NE(second.find("holds shard 1/2"), std::string::npos) << second;
}

TEST_F(ParallelTest, AShardCutShortIsCompletedByResume) {
  const auto cfg = config();
  const fs::path problems = *dir_ / "problems-resume.db", part = *dir_ / "part-resume.db";
  bench::ExperimentOptions make;
  make.problemsOnly = true;
  ASSERT_EQ(run(cfg, problems, make), "");
  bench::ExperimentOptions shard;
  shard.problemsFrom = problems;
  shard.shard = {1, 2};
  ASSERT_EQ(run(cfg, part, shard), "");
  const auto full = keysOf(part);
  ASSERT_EQ(full.size(), 4u);
  {
    // As if killed after its first run.
    auto store = bench::ResultStore::open(part);
    ASSERT_TRUE(store.ok());
    ASSERT_TRUE(store->exec("DELETE FROM runs WHERE id > (SELECT min(id) FROM runs);").ok());
  }
  EXPECT_EQ(keysOf(part).size(), 1u);
  shard.resume = true;
  ASSERT_EQ(run(cfg, part, shard), "");
  EXPECT_EQ(keysOf(part), full);
}

}  // namespace
}  // namespace voxbench
