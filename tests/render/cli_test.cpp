// `voxbench render` bad-input handling: clear message, non-zero exit, no PNG left behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <tuple>
#include <utility>

#include "../support/command.hpp"

namespace {

voxbench::testing::Outcome run(const std::string& args) {
  return voxbench::testing::runCommand(std::string(VOXBENCH_BINARY) + " " + args);
}

std::filesystem::path tmpPng(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("voxbench-cli-" + std::to_string(::getpid()) + "-" + name + ".png");
}

const std::string kMap = std::string("--map ") + VOXBENCH_ASSETS_DIR + "/maps/forest_gen_forest0.bt";

TEST(RenderCli, AMissingMapFailsWithItsName) {
  const auto out = tmpPng("missing");
  const auto r = run("render --map /nonexistent/map.bt --out " + out.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("/nonexistent/map.bt"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(RenderCli, AnUnwritableOutputFailsBeforeRendering) {
  const auto r = run("render " + kMap + " --out /nonexistent-dir/x.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("/nonexistent-dir"), std::string::npos) << r.output;
}

TEST(RenderCli, ZeroAndHugeSizesFail) {
  const auto out = tmpPng("size");
  for (const char* size : {"--width 0", "--height 100000"}) {
    const auto r = run("render " + kMap + " --out " + out.string() + " " + size);
    EXPECT_EQ(r.code, 1) << size;
    EXPECT_NE(r.output.find("image size"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

TEST(RenderCli, ACameraLookingAwayFails) {
  const auto out = tmpPng("away");
  const auto r = run("render " + kMap + " --out " + out.string() +
                     " --camera orbit --target 500,500,0 --distance 5 --width 64 --height 48");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("looks at nothing"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(RenderCli, ACameraInsideAnObstacleFails) {
  const auto out = tmpPng("inside");
  // The forest floor is occupied at z = 0.05 everywhere.
  const auto r = run("render " + kMap + " --out " + out.string() +
                     " --camera orbit --target 0,0,0.05 --distance 0.01 --pitch 0 --width 64 --height 48");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("inside an occupied voxel"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(RenderCli, ABadPathFileNamesTheLine) {
  const auto csv =
      std::filesystem::temp_directory_path() / ("voxbench-cli-" + std::to_string(::getpid()) + ".csv");
  {
    FILE* f = fopen(csv.c_str(), "w");
    fputs("0,0,1\n1,oops,1\n", f);
    fclose(f);
  }
  const auto r = run("render " + kMap + " --out " + tmpPng("csv").string() + " --path " + csv.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find(csv.string() + ":2"), std::string::npos) << r.output;
  std::filesystem::remove(csv);
}

// Writes `text` to a temporary CSV and returns its path.
std::filesystem::path writeCsv(const std::string& name, const char* text) {
  const auto csv = std::filesystem::temp_directory_path() /
                   ("voxbench-cli-" + std::to_string(::getpid()) + "-" + name + ".csv");
  FILE* f = fopen(csv.c_str(), "w");
  fputs(text, f);
  fclose(f);
  return csv;
}

TEST(RenderCli, APoseOfFiveOrSevenNumbersOrNotFiniteFailsNamingTheForm) {
  const auto out = tmpPng("pose");
  for (const auto& [option, numbers] :
       {std::pair{"--start", "1,2,1,0,0.1"}, std::pair{"--goal", "1,2,1,0,0.1,0.2,0.3"}}) {
    const auto r = run("render " + kMap + " --out " + out.string() + " --width 64 --height 48 " + option +
                       "=" + numbers);
    EXPECT_EQ(r.code, 1) << option;
    EXPECT_NE(r.output.find(std::string(option) +
                            ": expected 3, 4 or 6 comma-separated numbers "
                            "(x,y,z[,yaw[,roll,pitch]], angles in radians), got '" +
                            numbers + "'"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  const auto r =
      run("render " + kMap + " --out " + out.string() + " --width 64 --height 48 --start=1,2,1,0,nan,0");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("--start: 'nan' is not finite"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(RenderCli, APathLineWithTheWrongColumnCountNamesTheFileAndLine) {
  // Five numbers is no form; a pose line among point lines (or the reverse) mixes two forms.
  for (const auto& [name, text, where, expected] :
       {std::tuple{"five", "x,y,z,yaw,roll\n0,0,1,0,0.1\n1,0,1\n", ":2", "expected 3, 4 or 6"},
        std::tuple{"mixed", "x,y,z\n0,0,1\n1,0,1\n2,0,1,0,0.1,0.2\n", ":4", "expected 3 or 4"},
        std::tuple{"poses", "0,0,1,0,0,0\n\n1,0,1\n", ":3",
                   "expected 6 comma-separated numbers "
                   "(x,y,z,yaw,roll,pitch, as line 1)"}}) {
    const auto csv = writeCsv(name, text);
    const auto r = run("render " + kMap + " --out " + tmpPng(name).string() + " --path " + csv.string());
    EXPECT_EQ(r.code, 1) << name;
    EXPECT_NE(r.output.find(csv.string() + where + ": " + expected), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(tmpPng(name)));
    std::filesystem::remove(csv);
  }
}

TEST(RenderCli, TiltedPosesAndPathsAreDrawn) {
  const auto csv = writeCsv("tilted", "# x,y,z,yaw,roll,pitch\n-3,-3,1,0,0,-0.3\n0,-3,2,0,0.2,-0.3\n");
  const auto out = tmpPng("tilted");
  const auto r =
      run("render " + kMap + " --out " + out.string() +
          " --width 96 --height 64 --start=-3,-3,1,0,0.1,-0.3 --box-step 1 --path " + csv.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out));
  std::filesystem::remove(out);
  std::filesystem::remove(csv);
}

TEST(RenderCli, ASmallPictureIsWritten) {
  const auto out = tmpPng("ok");
  const auto r =
      run("render " + kMap + " --out " + out.string() + " --width 96 --height 64 --start=-3,-3,1,0.5");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out));
  std::filesystem::remove(out);
}

}  // namespace
