// Snapshot tests (label gl) of every figure type, a replay frame and a scene script, made by
// the `voxbench` binary from the fixed results database tests/data/small.db; and the figure
// CSVs checked against direct SQL on that database. Regenerate the golden files with:
//   ./scripts/update-golden
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../support/command.hpp"

#include "voxbench/plot/stats.hpp"
#include "voxbench/render/image.hpp"

namespace {

namespace fs = std::filesystem;

voxbench::testing::Outcome run(const std::string& args) {
  return voxbench::testing::runCommand(std::string(VOXBENCH_BINARY) + " " + args);
}

const std::string kDb = VOXBENCH_TEST_DATA_DIR "/small.db";
const std::string kMap = std::string("--map ") + VOXBENCH_ASSETS_DIR + "/maps/forest_gen_forest0.bt";

fs::path outDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("voxbench-fig-" + std::to_string(::getpid()) + "-" + name);
  fs::create_directories(d);
  return d;
}

// The figures of small.db at 480x270, made once per test binary.
const fs::path& figures() {
  static const fs::path dir = [] {
    const fs::path d = outDir("figures");
    const auto r = run("figures " + kDb + " " + kMap + " --out " + d.string() + " --width 480 --height 270");
    EXPECT_EQ(r.code, 0) << r.output;
    return d;
  }();
  return dir;
}

void expectGolden(const fs::path& actualPath, const std::string& goldenName) {
  const fs::path golden = fs::path(VOXBENCH_SOURCE_DIR) / "tests/golden" / goldenName;
  ASSERT_TRUE(fs::exists(actualPath)) << actualPath;
  if (std::getenv("VOXBENCH_UPDATE_GOLDEN")) {
    fs::copy_file(actualPath, golden, fs::copy_options::overwrite_existing);
    return;
  }
  auto actual = voxbench::render::readPng(actualPath);
  auto expected = voxbench::render::readPng(golden);
  ASSERT_TRUE(actual) << actual.error().describe();
  ASSERT_TRUE(expected) << expected.error().describe() << " (regenerate with ./scripts/update-golden)";
  const voxbench::render::CompareOptions options{40, 0.002, 1.0};
  const auto result = voxbench::render::compareImages(*actual, *expected, options);
  if (!result.passed) {
    const fs::path failures =
        fs::path(VOXBENCH_BINARY).parent_path().parent_path().parent_path() / "tests/plot/golden-failures";
    fs::create_directories(failures);
    const std::string stem = fs::path(goldenName).stem().string();
    (void)voxbench::render::writePng(*actual, failures / (stem + ".actual.png"));
    if (!result.diff.empty()) (void)voxbench::render::writePng(result.diff, failures / (stem + ".diff.png"));
  }
  EXPECT_TRUE(result.passed) << goldenName << ": " << result.summary(options);
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::vector<std::string>> csv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream ss(readFile(p));
  std::string line;
  while (std::getline(ss, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

std::vector<double> sqlColumn(const std::string& sql, const std::string& file = kDb) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  std::vector<double> out;
  while (sqlite3_step(st) == SQLITE_ROW) out.push_back(sqlite3_column_double(st, 0));
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}

const std::string kRunsOf =
    " FROM runs r JOIN experiments e ON r.experimentid = e.id JOIN plannerConfigs p ON r.plannerid = p.id ";

TEST(FiguresGl, StatusChartMatchesItsGolden) {
  expectGolden(figures() / "status_SE2.png", "fig_status_SE2.png");
}
TEST(FiguresGl, LengthBoxPlotMatchesItsGolden) {
  expectGolden(figures() / "length_SE2.png", "fig_length_SE2.png");
}
TEST(FiguresGl, SmoothnessBoxPlotMatchesItsGolden) {
  expectGolden(figures() / "smoothness_SE3.png", "fig_smoothness_SE3.png");
}
TEST(FiguresGl, ProgressChartMatchesItsGolden) {
  expectGolden(figures() / "progress_SE2.png", "fig_progress_SE2.png");
}
TEST(FiguresGl, TimeToFirstSolutionMatchesItsGolden) {
  expectGolden(figures() / "first_solution_SE2.png", "fig_first_solution_SE2.png");
}
TEST(FiguresGl, SampleResultRenderMatchesItsGolden) {
  expectGolden(figures() / "render_SE2.png", "fig_render_SE2.png");
}

TEST(FiguresGl, EveryFigureOfEverySpaceIsWrittenWithItsCsv) {
  for (const std::string space : {"SE2", "SE3"}) {
    for (const std::string kind : {"status", "length", "smoothness", "progress", "first_solution"}) {
      EXPECT_TRUE(fs::exists(figures() / (kind + "_" + space + ".png"))) << kind << " " << space;
      EXPECT_TRUE(fs::exists(figures() / (kind + "_" + space + ".csv"))) << kind << " " << space;
    }
    EXPECT_TRUE(fs::exists(figures() / ("render_" + space + ".png")));
  }
}

TEST(FiguresGl, StatusCsvCountsEqualADirectSqlCount) {
  for (const std::string space : {"SE2", "SE3"}) {
    const auto rows = csv(figures() / ("status_" + space + ".csv"));
    ASSERT_EQ(rows.size(), 4u);  // header + 3 planners
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const std::string where = " WHERE e.name = '" + space + "' AND p.name = '" + rows[i][0] + "'";
      const auto exact = sqlColumn("SELECT count(*)" + kRunsOf + where + " AND r.status = 6");
      const auto approx = sqlColumn("SELECT count(*)" + kRunsOf + where + " AND r.status = 5");
      const auto total = sqlColumn("SELECT count(*)" + kRunsOf + where);
      EXPECT_EQ(std::stoi(rows[i][1]), static_cast<int>(exact[0])) << space << " " << rows[i][0];
      EXPECT_EQ(std::stoi(rows[i][2]), static_cast<int>(approx[0])) << space << " " << rows[i][0];
      EXPECT_EQ(std::stoi(rows[i][6]), static_cast<int>(total[0])) << space << " " << rows[i][0];
    }
  }
}

TEST(FiguresGl, LengthCsvQuartilesEqualThoseOfTheExactRunsInTheDatabase) {
  for (const std::string space : {"SE2", "SE3"}) {
    const auto rows = csv(figures() / ("length_" + space + ".csv"));
    ASSERT_EQ(rows.size(), 4u);
    for (std::size_t i = 1; i < rows.size(); ++i) {
      auto v = sqlColumn("SELECT r.normalized_length" + kRunsOf + " WHERE e.name = '" + space +
                         "' AND p.name = '" + rows[i][0] + "' AND r.status = 6 ORDER BY r.normalized_length");
      EXPECT_EQ(std::stoul(rows[i][1]), v.size());
      if (v.empty()) continue;
      EXPECT_NEAR(std::stod(rows[i][4]), voxbench::plot::quantile(v, 0.25), 1e-6);
      EXPECT_NEAR(std::stod(rows[i][5]), voxbench::plot::quantile(v, 0.5), 1e-6);
      EXPECT_NEAR(std::stod(rows[i][6]), voxbench::plot::quantile(v, 0.75), 1e-6);
      EXPECT_NEAR(std::stod(rows[i][2]), v.front(), 1e-6);
    }
  }
}

// small.db with bounds for SE2 problem 0 (lower 5 m, best known 7 m) and SE2 problem 1 marked degraded.
TEST(FiguresGl, TheProblemsCsvAndTheBestKnownLengthsShowTheBoundsTheGapAndTheDegradedFlag) {
  const fs::path d = outDir("bounds");
  const fs::path db = d / "bounds.db";
  fs::remove(db);
  fs::copy_file(kDb, db);
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  ASSERT_EQ(
      sqlite3_exec(h,
                   "CREATE TABLE IF NOT EXISTS vb_bounds (space TEXT NOT NULL, idx INTEGER NOT NULL, "
                   "lower_bound REAL, lower_bound_method TEXT, lower_bound_seconds REAL, upper_bound REAL, "
                   "upper_bound_source TEXT, gap REAL, PRIMARY KEY (space, idx));"
                   "INSERT INTO vb_bounds VALUES ('SE2', 0, 5.0, 'visibility disc', 0.01, 7.0, "
                   "'ground truth (RRTstar)', 0.4);"
                   "ALTER TABLE vb_problems ADD COLUMN gt_degraded INTEGER;"  // small.db is older
                   "UPDATE vb_problems SET gt_degraded = 1 WHERE space = 'SE2' AND idx = 1;",
                   nullptr, nullptr, nullptr),
      SQLITE_OK)
      << sqlite3_errmsg(h);
  sqlite3_close(h);
  const auto r = run("figures " + db.string() + " " + kMap + " --out " + d.string() +
                     " --width 480 --height 270 --no-renders");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto problems = csv(d / "problems_SE2.csv");
  ASSERT_EQ(problems.size(), 3u);  // header + 2 problems
  ASSERT_EQ(problems[0].size(), 10u);
  EXPECT_EQ(problems[0][3], "reference_degraded");
  EXPECT_EQ(problems[0][9], "gap");
  EXPECT_EQ(problems[1][3], "0");
  EXPECT_DOUBLE_EQ(std::stod(problems[1][4]), 5.0);
  EXPECT_DOUBLE_EQ(std::stod(problems[1][7]), 7.0);
  EXPECT_EQ(problems[1][8], "ground truth (RRTstar)");
  EXPECT_NEAR(std::stod(problems[1][9]), 0.4, 1e-9);
  EXPECT_EQ(problems[2][3], "1") << "problem 1's reference is degraded";
  EXPECT_EQ(problems[2][9], "") << "problem 1 has no bounds";
  // Lengths against the best known path: problem 0's exact runs only, 100 = 7 m.
  const auto best = csv(d / "length_best_SE2.csv");
  ASSERT_EQ(best.size(), 4u);
  for (std::size_t i = 1; i < best.size(); ++i) {
    auto v = sqlColumn("SELECT 100.0 * r.solution_metres / 7.0" + kRunsOf +
                           " WHERE e.name = 'SE2' AND p.name = '" + best[i][0] +
                           "' AND r.status = 6 AND r.problem = 0 ORDER BY r.solution_metres",
                       db.string());
    EXPECT_EQ(std::stoul(best[i][1]), v.size()) << best[i][0];
    if (!v.empty()) {
      EXPECT_NEAR(std::stod(best[i][5]), voxbench::plot::quantile(v, 0.5), 1e-6) << best[i][0];
    }
  }
}

TEST(ReplayGl, AReplayFrameMatchesItsGolden) {
  const fs::path d = outDir("replay");
  const auto r =
      run("replay " + kDb + " " + kMap + " --space SE2 --problem 0 --run 1 --frames 3 --ground-truth --out " +
          d.string() + " --width 480 --height 270");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(d / "replay_SE2_p0_r1.png"));
  EXPECT_TRUE(fs::exists(d / "frames/0000.png"));
  EXPECT_TRUE(fs::exists(d / "frames/0002.png"));
  expectGolden(d / "frames/0001.png", "replay_SE2_p0_r1_frame1.png");
  fs::remove_all(d);
}

TEST(ReplayGl, ARobotOnTiltedStoredPosesIsDrawnTilted) {
  // small.db with every stored pose rolled 0.3 and pitched -0.4 (front up), as the terrain
  // ground model stores them; the same name, so the title matches.
  const fs::path d = outDir("replay-tilted");
  const fs::path tilted = d / "small.db";
  fs::copy_file(kDb, tilted, fs::copy_options::overwrite_existing);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(tilted.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(db,
                              "UPDATE vb_paths SET states = (SELECT json_group_array(json(json_set(value, "
                              "'$[3]', 0.3, '$[4]', -0.4))) FROM json_each(vb_paths.states))",
                              nullptr, nullptr, &err);
  EXPECT_EQ(rc, SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
  const std::string states = " FROM vb_paths, json_each(vb_paths.states) s";
  EXPECT_GT(sqlColumn("SELECT count(*)" + states, tilted.string()), std::vector<double>{0.0});
  EXPECT_EQ(sqlColumn("SELECT count(*)" + states +
                          " WHERE json_extract(s.value, '$[3]') != 0.3 OR "
                          "json_extract(s.value, '$[4]') != -0.4",
                      tilted.string()),
            std::vector<double>{0.0});
  for (const auto& [file, dir] : {std::pair{kDb, d / "level"}, std::pair{tilted.string(), d / "tilted"}}) {
    const auto r =
        run("replay " + file + " " + kMap + " --space SE2 --problem 0 --run 1 --planners RRTstar " +
            "--frames 3 --pitch 25 --width 480 --height 270 --out " + dir.string());
    ASSERT_EQ(r.code, 0) << r.output;
  }
  auto image = [&](const std::string& which, const std::string& name) {
    auto img = voxbench::render::readPng(d / which / name);
    EXPECT_TRUE(img) << img.error().describe();
    return img ? std::move(*img) : voxbench::render::Image(1, 1);
  };
  const voxbench::render::CompareOptions exact{30, 0.0, 255.0};
  // Without the robot the pictures are the same; with it, the tilted box covers other pixels.
  const auto still = voxbench::render::compareImages(image("tilted", "replay_SE2_p0_r1.png"),
                                                     image("level", "replay_SE2_p0_r1.png"), exact);
  EXPECT_TRUE(still.passed) << still.summary(exact);
  const auto robot = voxbench::render::compareImages(image("tilted", "frames/0001.png"),
                                                     image("level", "frames/0001.png"), exact);
  EXPECT_GT(robot.differingPixels, 60u) << robot.summary(exact);
  EXPECT_LT(robot.differingPixels, 2000u) << "only the robot box differs: " << robot.summary(exact);
  fs::remove_all(d);
}

TEST(ReplayGl, AMissingProblemOrRunIsAnErrorListingWhatExists) {
  const fs::path d = outDir("replay-missing");
  const auto p = run("replay " + kDb + " " + kMap + " --space SE2 --problem 7 --run 0 --out " + d.string());
  EXPECT_EQ(p.code, 1);
  EXPECT_NE(p.output.find("no problem 7 in space SE2; problems: 0, 1"), std::string::npos) << p.output;
  const auto r = run("replay " + kDb + " " + kMap + " --space SE2 --problem 0 --run 5 --out " + d.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("no run 5 of problem 0 in space SE2; runs: 0, 1"), std::string::npos) << r.output;
  const auto s =
      run("replay " + kDb + " " + kMap + " --space DUBINS --problem 0 --run 0 --out " + d.string());
  EXPECT_EQ(s.code, 1);
  EXPECT_NE(s.output.find("spaces: SE2, SE3"), std::string::npos) << s.output;
  EXPECT_FALSE(fs::exists(d / "frames"));
  fs::remove_all(d);
}

TEST(SceneGl, AScriptWithThePanelsShownMatchesItsGolden) {
  const fs::path d = outDir("scene");
  const auto r = run("scene " VOXBENCH_SOURCE_DIR "/tests/ui/scenes/small_ui.yaml --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.output;
  expectGolden(d / "small_ui.png", "scene_small_ui.png");
  EXPECT_TRUE(fs::exists(d / "orbit/0001.png"));
  fs::remove_all(d);
}

TEST(SceneGl, AScriptErrorNamesTheScriptLineAndTheValidPaths) {
  const fs::path d = outDir("scene-bad");
  const fs::path script = d / "bad.yaml";
  std::ofstream(script) << "results: " << kDb << "\nmap: " << VOXBENCH_ASSETS_DIR
                        << "/maps/forest_gen_forest0.bt\nsteps:\n  - set: {Trial/Planners/RRTstr: true}\n";
  const auto r = run("scene " + script.string() + " --out " + d.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("bad.yaml:4: unknown widget 'Trial/Planners/RRTstr'"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("Trial/Planners/RRTstar: bool"), std::string::npos) << r.output;
  fs::remove_all(d);
}

}  // namespace
