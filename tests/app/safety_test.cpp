// Results that cannot be silently wrong: one writer per database (a second `voxbench run`, with or
// without --force or --resume, is refused and concurrent starts never duplicate rows); resume only
// when the experiment's meaning matches (map content, settings), whatever the spelling of paths;
// problem making that only its own planner parameters reach.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/command.hpp"
#include "../support/synthetic_map.hpp"
#include "voxbench/bench/writer_lock.hpp"

namespace voxbench {
namespace {
namespace fs = std::filesystem;

using testing::Outcome;

// VOXBENCH_TEST_BINARY runs these tests against another build (e.g. one from before a fix).
std::string binary() {
  const char* other = std::getenv("VOXBENCH_TEST_BINARY");
  return other ? other : VOXBENCH_BINARY;
}

FILE* start(const std::string& args) {
  return testing::startCommand("VOXBENCH_DEBUG_PLANNERS=1 " + binary() + " " + args);
}

Outcome finish(FILE* p) {
  return testing::finishCommand(p);
}

std::int64_t count(const fs::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  std::int64_t n = -1;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr) == SQLITE_OK && sqlite3_step(s) == SQLITE_ROW)
      n = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
  }
  sqlite3_close(h);
  return n;
}

class Writer : public ::testing::Test {
 protected:
  void SetUp() override {
    map_ = testing::writeBt(testing::wallWithGap(), dir_ / "wall.bt");
    // The free side of the wall: the debug planner's straight path is valid, so every run is fast.
    config_ = dir_ / "tiny.yaml";
    std::ofstream(config_)
        << "octomap_file: " << map_.string()
        << "\nselected_planners: [DebugFaultPlanner]\nplanner_timeout: 0.2\nepochs: 2\n"
           "batch_size: 2\nstate_spaces: [SE2]\n"
           "state_space_bounds: {minx: 2, maxx: 9, miny: -9, maxy: 9, minz: 0.5, maxz: 1.5, "
           "minyaw: -3, maxyaw: 3}\n"
           "robot_body_dimens: {x: 1.0, y: 0.6, z: 0.4}\nrobot_z: 1.0\n"
           "min_euclidean_dist_start_to_goal: 3\n"
           "solvability_check: {planner: DebugFaultPlanner, time: 0.2}\n"
           "ground_truth: {planner: DebugFaultPlanner, time: 0.2}\n";
  }
  std::string runArgs(const std::string& extra, const fs::path& config = {}) const {
    return "run " + (config.empty() ? config_ : config).string() + " --quiet --out " + db().string() + " " +
           extra;
  }
  // The fixture's config with its solvability_check replaced by `solvability`, plus `extra`.
  fs::path withSolvability(const std::string& name, const std::string& solvability,
                           const std::string& extra = "") const {
    std::ifstream in(config_);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string first = "solvability_check: {planner: DebugFaultPlanner, time: 0.2}\n";
    text.replace(text.find(first), first.size(), "solvability_check: " + solvability + "\n");
    const fs::path p = dir_ / name;
    std::ofstream(p) << text << extra;
    return p;
  }
  // The fixture's config with the top-level keys of `extra` set to its values.
  fs::path writeConfig(const std::string& name, const std::string& extra) const {
    std::vector<std::string> replaced;
    std::istringstream lines(extra);
    for (std::string line; std::getline(lines, line);) replaced.push_back(line.substr(0, line.find(':') + 1));
    std::ifstream in(config_);
    std::string text;
    for (std::string line; std::getline(in, line);) {
      bool keep = true;
      for (const auto& key : replaced) keep = keep && line.rfind(key, 0) != 0;
      if (keep) text += line + "\n";
    }
    const fs::path p = dir_ / name;
    std::ofstream(p) << text << extra;
    return p;
  }
  fs::path db() const { return dir_ / "out.db"; }

  testing::TempDir dir_;
  fs::path map_, config_;
};

TEST_F(Writer, ASecondWriterIsRefusedNamingTheHolder) {
  auto held = bench::WriterLock::acquire(db());
  ASSERT_TRUE(held) << held.error().describe();
  const Outcome o = finish(start(runArgs("")));
  EXPECT_EQ(o.code, 1) << o.output;
  const std::string expected = "is being written by pid " + std::to_string(::getpid()) + " on ";
  EXPECT_NE(o.output.find(expected), std::string::npos) << o.output;
  EXPECT_NE(o.output.find(" since "), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(db())) << "nothing may be created while another process writes";
}

TEST_F(Writer, ForceAgainstALiveWriterDeletesNothing) {
  const Outcome first = finish(start(runArgs("")));
  ASSERT_EQ(first.code, 0) << first.output;
  ASSERT_EQ(count(db(), "SELECT count(*) FROM runs"), 4);
  {
    auto held = bench::WriterLock::acquire(db());
    ASSERT_TRUE(held) << held.error().describe();
    const Outcome forced = finish(start(runArgs("--force")));
    EXPECT_EQ(forced.code, 1) << forced.output;
    EXPECT_NE(forced.output.find("is being written by pid"), std::string::npos) << forced.output;
    EXPECT_EQ(count(db(), "SELECT count(*) FROM runs"), 4) << "the live database must survive --force";
  }
  const Outcome again = finish(start(runArgs("--force")));
  EXPECT_EQ(again.code, 0) << "the lock is released with its holder: " << again.output;
}

TEST_F(Writer, TheLockIsReleasedWhenItsHolderEnds) {
  { auto held = bench::WriterLock::acquire(db()); }
  auto again = bench::WriterLock::acquire(db());
  EXPECT_TRUE(again) << again.error().describe();
}

TEST_F(Writer, SimultaneousStartsAndResumesNeverDuplicateRows) {
  for (const char* mode : {"", "--resume"}) {
    FILE* a = start(runArgs(mode));
    FILE* b = start(runArgs(mode));
    const Outcome oa = finish(a), ob = finish(b);
    for (const Outcome* o : {&oa, &ob}) {
      if (o->code != 0) {
        EXPECT_EQ(o->code, 1) << o->output;
        EXPECT_NE(o->output.find("is being written by pid"), std::string::npos) << o->output;
      }
    }
    EXPECT_TRUE(oa.code == 0 || ob.code == 0) << oa.output << "\n" << ob.output;
    EXPECT_EQ(count(db(), "SELECT count(*) FROM experiments"), 1) << mode;
    EXPECT_EQ(count(db(), "SELECT count(*) FROM runs"), 4) << mode;
    EXPECT_EQ(count(db(), "SELECT count(*) FROM vb_problems"), 2) << mode;
  }
}

TEST_F(Writer, ResumeRefusesAnotherMapAtTheSamePath) {
  ASSERT_EQ(finish(start(runArgs(""))).code, 0);
  auto tree = testing::wallWithGap();
  testing::fillBox(tree, 4, 4, 0, 5, 5, 2);
  tree.updateInnerOccupancy();
  testing::writeBt(tree, map_);
  const Outcome o = finish(start(runArgs("--resume")));
  EXPECT_EQ(o.code, 1) << o.output;
  EXPECT_NE(o.output.find("content changed"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find(map_.string()), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("pass --resume"), std::string::npos) << o.output;
  EXPECT_EQ(count(db(), "SELECT count(*) FROM runs"), 4);
}

TEST_F(Writer, ResumeAcceptsTheSameExperimentUnderAnotherSpelling) {
  ASSERT_EQ(finish(start(runArgs(""))).code, 0);
  // ./out.db from the database's folder, a renamed copy of the config, a copied database.
  const fs::path renamed = dir_ / "renamed.yaml";
  fs::copy_file(config_, renamed);
  const std::string cd = "cd " + dir_.path().string() + " && ";
  const Outcome dot = finish(::popen((cd + "VOXBENCH_DEBUG_PLANNERS=1 " + binary() + " run " +
                                      renamed.string() + " --quiet --out ./out.db --resume 2>&1")
                                         .c_str(),
                                     "r"));
  EXPECT_EQ(dot.code, 0) << dot.output;
  EXPECT_NE(dot.output.find("0 new, 4 already stored"), std::string::npos) << dot.output;
  const fs::path copy = dir_ / "copy.db";
  fs::copy_file(db(), copy);
  if (fs::exists(db().string() + "-wal")) fs::copy_file(db().string() + "-wal", copy.string() + "-wal");
  const Outcome copied =
      finish(start("run " + config_.string() + " --quiet --out " + copy.string() + " --resume"));
  EXPECT_EQ(copied.code, 0) << copied.output;
  EXPECT_NE(copied.output.find("0 new, 4 already stored"), std::string::npos) << copied.output;
}

TEST_F(Writer, ResumeNamesWhatDiffersAndNeverAsksForTheResumeGiven) {
  ASSERT_EQ(finish(start(runArgs(""))).code, 0);
  const fs::path changed = writeConfig("changed.yaml", "seed: 7\n");
  const Outcome o = finish(start(runArgs("--resume", changed)));
  EXPECT_EQ(o.code, 1) << o.output;
  EXPECT_NE(o.output.find("seed"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("--resume"), std::string::npos) << o.output;
  const Outcome checker = finish(start(runArgs("--resume --checker fcl")));
  EXPECT_EQ(checker.code, 1) << checker.output;
  EXPECT_NE(checker.output.find("collision_checker"), std::string::npos) << checker.output;
}

TEST_F(Writer, BenchmarkedPlannersParamsDoNotReachProblemMaking) {
  // The benchmarked DebugFaultPlanner aborts; the same planner making the problems must not.
  const fs::path cfg = writeConfig("leak.yaml", "planner_params: {DebugFaultPlanner: {fault: abort}}\n");
  const Outcome o = finish(start(runArgs("", cfg)));
  EXPECT_EQ(o.code, 0) << o.output;
  EXPECT_EQ(count(db(), "SELECT count(*) FROM vb_problems"), 2) << o.output;
  EXPECT_EQ(count(db(), "SELECT count(*) FROM runs WHERE status = 7"), 4) << "the benchmarked runs crash";
}

TEST_F(Writer, ProblemMakingPlannersTakeTheirOwnParams) {
  const Outcome o = finish(start(runArgs(
      "", withSolvability("own.yaml", "{planner: DebugFaultPlanner, time: 0.2, params: {fault: abort}}",
                          "max_problem_attempts: 2\n"))));
  EXPECT_EQ(o.code, 1) << o.output;
  EXPECT_NE(o.output.find("SIGABRT"), std::string::npos) << o.output;
  fs::remove(db());
  const Outcome ok = finish(start(runArgs(
      "", withSolvability("shown.yaml", "{planner: DebugFaultPlanner, time: 0.2, params: {fault: none}}"))));
  ASSERT_EQ(ok.code, 0) << ok.output;
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db().c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(h, "SELECT value FROM vb_meta WHERE key = 'config_yaml'", -1, &s, nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  const std::string yaml = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
  sqlite3_finalize(s);
  sqlite3_close(h);
  const auto at = yaml.find("solvability_check:");
  ASSERT_NE(at, std::string::npos) << yaml;
  EXPECT_NE(yaml.find("fault: none", at), std::string::npos) << "the stored config shows them: " << yaml;
}

TEST_F(Writer, AFinishedDatabaseIsOneSelfContainedFileThatOpensFromAReadOnlyFolder) {
  ASSERT_EQ(finish(start(runArgs(""))).code, 0);
  EXPECT_FALSE(fs::exists(db().string() + "-wal"));
  EXPECT_FALSE(fs::exists(db().string() + "-shm"));
  char header[20] = {0};
  std::ifstream(db(), std::ios::binary).read(header, sizeof header);
  EXPECT_EQ(header[18], 1) << "journal_mode DELETE (file format 1), not WAL (2)";
  EXPECT_EQ(header[19], 1);
  const fs::path ro = dir_ / "readonly";
  fs::create_directories(ro);
  fs::copy_file(db(), ro / "copy.db");
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                          fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  EXPECT_EQ(count(ro / "copy.db", "SELECT count(*) FROM runs"), 4);
  const Outcome exported =
      finish(start("export " + (ro / "copy.db").string() + " --csv " + (dir_ / "runs.csv").string()));
  EXPECT_EQ(exported.code, 0) << exported.output;
  fs::permissions(ro, fs::perms::owner_all);
  const Outcome snapshot =
      finish(start("export " + db().string() + " --sqlite " + (dir_ / "snap.db").string()));
  ASSERT_EQ(snapshot.code, 0) << snapshot.output;
  std::ifstream(dir_ / "snap.db", std::ios::binary).read(header, sizeof header);
  EXPECT_EQ(header[18], 1);
  EXPECT_EQ(count(dir_ / "snap.db", "SELECT count(*) FROM runs"), 4);
}

TEST_F(Writer, SigintStopsKillsTheChildAndSaysHowToContinue) {
  const fs::path cfg =
      writeConfig("hang.yaml", "planner_params: {DebugFaultPlanner: {fault: hang}}\nplanner_timeout: 20\n");
  const fs::path log = dir_ / "stop.log";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::setenv("VOXBENCH_DEBUG_PLANNERS", "1", 1);
    const std::string bin = binary();
    ::execl(bin.c_str(), bin.c_str(), "run", cfg.c_str(), "--quiet", "--out", db().c_str(), nullptr);
    ::_exit(127);
  }
  // Wait until the first benchmarked run (it hangs) has its child.
  std::string children;
  for (int i = 0; i < 200 && children.empty(); ++i) {
    ::usleep(50000);
    if (count(db(), "SELECT count(*) FROM vb_problems") < 1) continue;
    std::ifstream c("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
    std::getline(c, children);
  }
  ASSERT_FALSE(children.empty()) << "no child to stop";
  ::usleep(200000);
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  std::ifstream in(log);
  const std::string output((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping: " << output;
  EXPECT_EQ(WEXITSTATUS(status), 130) << output;
  EXPECT_NE(output.find("stopped: 0 runs kept in " + db().string()), std::string::npos) << output;
  EXPECT_NE(
      output.find("continue with `voxbench run " + cfg.string() + " --out " + db().string() + " --resume`"),
      std::string::npos)
      << output;
  std::istringstream pids(children);
  for (pid_t child; pids >> child;) EXPECT_NE(::kill(child, 0), 0) << "child " << child << " still runs";
}

TEST_F(Writer, ACrashedGroundTruthIsRetriedThenMarkedDegradedWithOneWarning) {
  const fs::path cfg = writeConfig("gt.yaml", "ground_truth: {planner: DebugAbort, time: 0.2}\n");
  const Outcome o = finish(start("run " + cfg.string() + " --out " + db().string()));
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_EQ(count(db(), "SELECT count(*) FROM vb_problems WHERE gt_degraded = 1"), 2);
  EXPECT_EQ(count(db(), "SELECT count(*) FROM vb_rejected WHERE reason LIKE '%SIGABRT%'"), 6)
      << "each problem's ground truth ran 3 times";
  std::size_t warnings = 0;
  for (std::size_t at = 0; (at = o.output.find("warning: SE2 problem ", at)) != std::string::npos; ++at) {
    ++warnings;
  }
  EXPECT_EQ(warnings, 2u) << "one line per problem: " << o.output;
  EXPECT_NE(o.output.find("reference degraded"), std::string::npos) << o.output;
  const fs::path csv = dir_ / "runs.csv";
  ASSERT_EQ(finish(start("export " + db().string() + " --csv " + csv.string())).code, 0);
  std::ifstream in(csv);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_NE(header.find(",reference_degraded"), std::string::npos) << header;
  // The flag's column in the header, and the same column in the row.
  const auto column = [](const std::string& line, std::size_t k) {
    std::istringstream fields(line);
    std::string f;
    for (std::size_t i = 0; i <= k && std::getline(fields, f, ','); ++i) {
    }
    return f;
  };
  std::size_t k = 0;
  while (column(header, k) != "reference_degraded" && k < 200) ++k;
  EXPECT_EQ(column(row, k), "1") << row;
}

TEST_F(Writer, StaleInnerNodesAreWarnedInInfoAndRunAndRepairedOnRequest) {
  auto tree = testing::wallWithGap();
  for (auto it = tree.begin_tree(), end = tree.end_tree(); it != end; ++it) {
    if (!it.isLeaf()) it->setLogOdds(-2.0f);  // every inner node free, as in some public .ot files
  }
  const fs::path stale = dir_ / "stale.ot";
  ASSERT_TRUE(tree.write(stale.string()));
  const Outcome info = finish(start("info " + stale.string()));
  EXPECT_EQ(info.code, 0) << info.output;
  EXPECT_NE(info.output.find("occupied leaves are invisible to FCL because their parents are marked free"),
            std::string::npos)
      << info.output;
  const fs::path cfg = writeConfig("stale.yaml", "octomap_file: " + stale.string() + "\n");
  const Outcome warned = finish(start(runArgs("", cfg)));
  EXPECT_NE(warned.output.find("warning: " + stale.string() + ": "), std::string::npos) << warned.output;
  fs::remove(db());
  const fs::path repaired = writeConfig(
      "repaired.yaml", "octomap_file: " + stale.string() + "\nmap_repair: update_inner_occupancy\n");
  const Outcome ok = finish(start(runArgs("", repaired)));
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_EQ(ok.output.find("invisible"), std::string::npos) << ok.output;
  EXPECT_EQ(count(db(),
                  "SELECT count(*) FROM vb_meta WHERE key = 'map_repair' AND value = "
                  "'update_inner_occupancy'"),
            1);
}

TEST_F(Writer, BoundsOutsideTheMapAndDegenerateBoundsAreRefused) {
  const std::string bounds =
      "state_space_bounds: {minx: 100, maxx: 120, miny: -9, maxy: 9, minz: 0.5, "
      "maxz: 1.5, minyaw: -3, maxyaw: 3}\n";
  const Outcome outside = finish(start(runArgs("", writeConfig("outside.yaml", bounds))));
  EXPECT_EQ(outside.code, 1) << outside.output;
  EXPECT_NE(outside.output.find("lie entirely outside the map: the map's extent is x [-10, 10]"),
            std::string::npos)
      << outside.output;
  EXPECT_NE(outside.output.find("allow_outside_map: true"), std::string::npos) << outside.output;
  EXPECT_FALSE(fs::exists(db()));
  const Outcome low = finish(start(runArgs("", writeConfig("low.yaml", "robot_z: -5\n"))));
  EXPECT_EQ(low.code, 1) << low.output;
  EXPECT_NE(low.output.find("robot_z -5 is below the map"), std::string::npos) << low.output;
  const Outcome flat = finish(
      start(runArgs("", writeConfig("flat.yaml",
                                    "state_space_bounds: {minx: 3, maxx: 3, miny: -9, maxy: 9, minz: 0.5, "
                                    "maxz: 1.5, minyaw: -3, maxyaw: 3}\n"))));
  EXPECT_EQ(flat.code, 1) << flat.output;
  EXPECT_NE(flat.output.find("expected minx < maxx, got minx 3 == maxx 3"), std::string::npos) << flat.output;
}

TEST_F(Writer, BadPlannerParamsAreRefusedNamingFileLinePlannerAndParameter) {
  for (const auto& [value, expected] : std::vector<std::pair<std::string, std::string>>{
           {"{range: abc}", "invalid value 'abc' for RRTstar's parameter range: expected a number"},
           {"{range: true}", "invalid value 'true' for RRTstar's parameter range: expected a number"},
           {"{range: -5}", "invalid value '-5' for RRTstar's parameter range: expected a number >= 0"},
           {"{goal_bias: 2.0}",
            "invalid value '2.0' for RRTstar's parameter goal_bias: expected a number in [0"}}) {
    const fs::path cfg = writeConfig("params.yaml", "planner_params:\n  RRTstar: " + value + "\n");
    const Outcome o = finish(start(runArgs("", cfg)));
    EXPECT_EQ(o.code, 1) << o.output;
    EXPECT_NE(o.output.find(cfg.string() + ":"), std::string::npos) << o.output;
    EXPECT_NE(o.output.find(": planner_params.RRTstar."), std::string::npos) << o.output;
    EXPECT_NE(o.output.find(expected), std::string::npos) << o.output;
    EXPECT_FALSE(fs::exists(db()));
  }
  const fs::path unused = writeConfig("unused.yaml", "planner_params:\n  RRTstar: {range: 2}\n");
  const Outcome o = finish(start(runArgs("", unused)));
  EXPECT_EQ(o.code, 0) << o.output;
  EXPECT_NE(o.output.find("warning: " + unused.string() + ":"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("RRTstar is not in selected_planners"), std::string::npos) << o.output;
}

TEST_F(Writer, NonsenseCommandLineValuesAreRefused) {
  ASSERT_EQ(finish(start(runArgs(""))).code, 0);
  const Outcome csv = finish(start("export " + db().string() + " --csv " + dir_.path().string()));
  EXPECT_EQ(csv.code, 1) << csv.output;
  EXPECT_NE(csv.output.find("is a directory"), std::string::npos) << csv.output;
  const fs::path poses = dir_ / "poses.csv";
  std::ofstream(poses) << "1,1,1,0,0,0\n";
  const Outcome box =
      finish(start("collide " + map_.string() + " --box 1e300,1,1 --poses " + poses.string()));
  EXPECT_EQ(box.code, 1) << box.output;
  EXPECT_NE(box.output.find("at most 100 m"), std::string::npos) << box.output;
#ifdef VOXBENCH_WITH_RENDER
  const std::string render = "render --map " + map_.string() + " --out " + (dir_ / "x.png").string();
  for (const char* bad : {"--fov 0", "--fov 180", "--yaw nan", "--lod 99"}) {
    const Outcome o = finish(start(render + " " + std::string(bad)));
    EXPECT_NE(o.code, 0) << bad << ": " << o.output;
    EXPECT_FALSE(fs::exists(dir_ / "x.png")) << bad;
  }
#endif
}

}  // namespace
}  // namespace voxbench
