// The command line on bad input: a clear `error:` message naming the file, key or line, a
// non-zero exit, no stack dump, and nothing lost.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include "../support/command.hpp"
#include "../support/synthetic_map.hpp"

namespace voxbench {
namespace {
namespace fs = std::filesystem;

using testing::Outcome;

Outcome run(const std::string& args) {
  return testing::runCommand(std::string(VOXBENCH_BINARY) + " " + args);
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override { map_ = testing::writeBt(testing::wallWithGap(), dir_ / "wall.bt"); }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  std::string config(const std::string& extra) const {
    return "octomap_file: " + map_.string() +
           "\nselected_planners: [RRTstar]\nplanner_timeout: 0.2\nepochs: 1\nbatch_size: 1\n"
           "state_space_bounds: {minx: -9, maxx: 9, miny: -9, maxy: 9, minz: 0.5, maxz: 1.5, minyaw: -3, "
           "maxyaw: 3}\n"
           "robot_body_dimens: {x: 1.0, y: 0.6, z: 0.4}\nrobot_z: 1.0\nmin_euclidean_dist_start_to_goal: 5\n"
           "solvability_check: {planner: RRTstar, time: 0.5}\nground_truth: {planner: RRTstar, time: 0.5}\n" +
           extra;
  }
  static void expectCleanFailure(const Outcome& o) {
    EXPECT_EQ(o.code, 1) << o.output;
    EXPECT_NE(o.output.find("error: "), std::string::npos) << o.output;
    EXPECT_EQ(o.output.find("terminate called"), std::string::npos) << "no uncaught exception: " << o.output;
    EXPECT_EQ(o.output.find("Aborted"), std::string::npos) << o.output;
  }

  testing::TempDir dir_;
  fs::path map_;
};

TEST_F(Cli, AMalformedConfigNamesTheFileAndLine) {
  const fs::path cfg = write("bad.yaml", config("planner_timeout: [1.0\n"));
  const Outcome o = run("run " + cfg.string() + " --out " + (dir_ / "x.db").string());
  expectCleanFailure(o);
  EXPECT_NE(o.output.find("bad.yaml:"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("malformed YAML"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(dir_ / "x.db")) << "nothing is created for a config that does not load";
}

TEST_F(Cli, AnUnknownPlannerListsTheValidNames) {
  const fs::path cfg =
      write("planner.yaml", config("").replace(config("").find("[RRTstar]"), 9, "[RRTstar, Dijkstra]"));
  const Outcome o = run("run " + cfg.string() + " --out " + (dir_ / "x.db").string());
  expectCleanFailure(o);
  EXPECT_NE(o.output.find("planner.yaml:2: selected_planners[1]"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("BITstar"), std::string::npos) << "lists the valid names: " << o.output;
}

TEST_F(Cli, AnUnknownPlannerParameterFailsBeforeAnyRun) {
  const fs::path cfg = write("param.yaml", config("planner_params:\n  RRTstar: {rang: 2.0}\n"));
  const fs::path db = dir_ / "param.db";
  const Outcome o = run("run " + cfg.string() + " --out " + db.string());
  expectCleanFailure(o);
  EXPECT_NE(o.output.find("param.yaml:13: planner_params.RRTstar.rang"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("range"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(db)) << "no database is created for a config that fails validation";
}

TEST_F(Cli, AMissingMapIsAClearError) {
  const fs::path cfg =
      write("missing.yaml", config("").replace(0, 14 + map_.string().size(), "octomap_file: nowhere.bt"));
  const Outcome o = run("run " + cfg.string());
  expectCleanFailure(o);
  EXPECT_NE(o.output.find("nowhere.bt"), std::string::npos) << o.output;
  const Outcome info = run("info " + (dir_ / "nowhere.bt").string());
  expectCleanFailure(info);
  EXPECT_NE(info.output.find("map file not found"), std::string::npos) << info.output;
}

TEST_F(Cli, ACorruptMapIsAClearError) {
  const fs::path bad =
      write("corrupt.bt", "# Octomap OcTree binary file\nid OcTree\nsize 99999\nres 0.1\ndata\n\x01\x02");
  const Outcome o = run("info " + bad.string());
  expectCleanFailure(o);
  EXPECT_NE(o.output.find("corrupt.bt: truncated or corrupt OctoMap data"), std::string::npos) << o.output;
  const fs::path cfg = write(
      "corrupt.yaml", config("").replace(0, 14 + map_.string().size(), "octomap_file: " + bad.string()));
  expectCleanFailure(run("run " + cfg.string() + " --out " + (dir_ / "c.db").string()));
}

TEST_F(Cli, AStartThatCannotBeSampledSaysWhyAndLeavesNoEmptyDatabase) {
  // Bounds inside the wall: every start collides.
  const fs::path cfg =
      write("walled.yaml", config("max_sample_attempts: 300\n")
                               .replace(config("").find("{minx: -9, maxx: 9, miny: -9, maxy: 9"), 37,
                                        "{minx: -0.1, maxx: 0.1, miny: -5, maxy: 0"));
  const fs::path db = dir_ / "walled.db";
  const Outcome o = run("run " + cfg.string() + " --out " + db.string());
  expectCleanFailure(o);
  EXPECT_NE(o.output.find("no valid start found in 300 samples"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(db)) << "a database with no problem and no run would block the corrected config";
  EXPECT_NE(o.output.find("no problem or run was stored"), std::string::npos) << o.output;
}

TEST_F(Cli, AnUnusableOutSaysWhichAndWhy) {
  const fs::path cfg = write("ok.yaml", config(""));
  const Outcome dir = run("run " + cfg.string() + " --out " + dir_.path().string());
  expectCleanFailure(dir);
  EXPECT_NE(dir.output.find("is a directory"), std::string::npos) << dir.output;
  const fs::path file = write("plain.txt", "x");
  const Outcome parent = run("run " + cfg.string() + " --out " + (file / "r.db").string());
  expectCleanFailure(parent);
  EXPECT_NE(parent.output.find("plain.txt is a file, not a folder"), std::string::npos) << parent.output;
  const fs::path foreign = dir_ / "foreign.db";
  ASSERT_EQ(std::system(("sqlite3 " + foreign.string() +
                         " 'CREATE TABLE notes (t TEXT); INSERT INTO notes VALUES (1);'")
                            .c_str()),
            0);
  const auto before = fs::file_size(foreign);
  const Outcome other = run("run " + cfg.string() + " --out " + foreign.string());
  expectCleanFailure(other);
  EXPECT_NE(other.output.find("voxbench did not create"), std::string::npos) << other.output;
  EXPECT_EQ(fs::file_size(foreign), before) << "nothing is added to a foreign database";
  EXPECT_FALSE(fs::exists(foreign.string() + "-wal"));
}

TEST_F(Cli, ExportOfAMissingOrForeignDatabaseIsAClearError) {
  expectCleanFailure(run("export " + (dir_ / "none.db").string() + " --csv " + (dir_ / "x.csv").string()));
  const fs::path text = write("notes.db", "not a database");
  const Outcome o = run("export " + text.string() + " --csv " + (dir_ / "x.csv").string());
  expectCleanFailure(o);
  EXPECT_NE(o.output.find("notes.db"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(dir_ / "x.csv"));
}

TEST_F(Cli, AStoredTrialReRunsFromItsSeedAndSaysWhetherItReproduced) {
  // FMT* draws a fixed number of samples and stops on its own: from the same seed it must
  // reproduce its run exactly.
  const std::string text = config("").replace(config("").find("[RRTstar]"), 9, "[FMT]");
  const fs::path cfg =
      write("fmt.yaml", text.substr(0, text.find("planner_timeout: 0.2")) + "planner_timeout: 2.0" +
                            text.substr(text.find("planner_timeout: 0.2") + 20));
  const fs::path db = dir_ / "fmt.db";
  const Outcome made = run("run " + cfg.string() + " --out " + db.string() + " --quiet");
  ASSERT_EQ(made.code, 0) << made.output;
  const Outcome again = run("rerun " + db.string() + " --space SE2 --problem 0 --run 0 --planner FMT*");
  EXPECT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("reproduced exactly"), std::string::npos) << again.output;
  const Outcome missing = run("rerun " + db.string() + " --space SE2 --problem 0 --run 5 --planner FMT");
  expectCleanFailure(missing);
  EXPECT_NE(missing.output.find("no run 5 of FMT"), std::string::npos) << missing.output;
}

TEST_F(Cli, BenchCollisionTimesEveryStrategyAndChecksThatTheyAgree) {
  const Outcome o = run("bench collision --map " + map_.string() + " --poses 4000 --strategies");
  EXPECT_EQ(o.code, 0) << o.output;
  EXPECT_NE(o.output.find("(default)"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("\nwalk, "), std::string::npos) << o.output;
  // The default strategy in the baseline code too (the only code where the CPU lacks x86-64-v3).
  EXPECT_NE(o.output.find(", baseline x86-64"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("rotated sweep"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("disagreements:    0 (between strategies)"), std::string::npos) << o.output;
}

TEST_F(Cli, BenchCollisionRunsTheBaselineCodeWhenAskedAndStillAgreesWithFcl) {
  const Outcome o = run("bench collision --map " + map_.string() + " --poses 4000 --baseline-code");
  EXPECT_EQ(o.code, 0) << o.output;
  EXPECT_NE(o.output.find("code: baseline x86-64"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("disagreements:    0"), std::string::npos) << o.output;
}

TEST_F(Cli, BenchMotionComparesBothValidatorsWithBothCheckersInEverySpace) {
  const Outcome o = run("bench motion --map " + map_.string() + " --motions 2000 --fcl-every 10");
  EXPECT_EQ(o.code, 0) << o.output;
  for (const char* space : {"\nSE2: ", "\nSE3: ", "\nDUBINS: ", "\nREEDS: "}) {
    EXPECT_NE(o.output.find(space), std::string::npos) << space << o.output;
  }
  EXPECT_NE(o.output.find("  fast          fcl    |"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("\ndisagreements: 0\n"), std::string::npos) << o.output;
  expectCleanFailure(run("bench motion --map " + map_.string() + " --space SE4"));
  expectCleanFailure(run("bench motion --map " + (dir_ / "missing.bt").string()));
}

TEST_F(Cli, BenchNeighborsRunsBothStructuresWithBothCheckersForAFixedNumberOfIterations) {
  const fs::path cfg = write("nn.yaml", config("min_turning_radius: 1.0\n"));
  const Outcome o = run("bench neighbors --config " + cfg.string() + " --iterations 60");
  EXPECT_EQ(o.code, 0) << o.output;
  for (const char* row : {"  SE2    fcl    ompl      |         60", "  DUBINS voxel  planar    |         60",
                          "  REEDS  fcl    planar    |         60"}) {
    EXPECT_NE(o.output.find(row), std::string::npos) << row << "\n" << o.output;
  }
  expectCleanFailure(run("bench neighbors --config " + cfg.string() + " --space SE3"));
  expectCleanFailure(run("bench neighbors --config " + cfg.string() + " --planner PRMstar --iterations 5"));
}

TEST_F(Cli, UsageErrorsExitWithCodeTwo) {
  EXPECT_EQ(run("run").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
}

}  // namespace
}  // namespace voxbench
