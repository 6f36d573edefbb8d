// scripts/bench-report: it reads the real `bench collision` and `bench motion` output into
// docs/benchmarks.md's tables, and when a command's output lacks a figure it fails and leaves the
// old document as it was.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "../support/command.hpp"
#include "../support/synthetic_map.hpp"

namespace voxbench {
namespace {
namespace fs = std::filesystem;

using testing::Outcome;
using testing::slurp;

Outcome report(const std::string& args) {
  return testing::runCommand(std::string(VOXBENCH_SOURCE_DIR) + "/scripts/bench-report " + args);
}

TEST(BenchReport, WritesTheCollisionTableFromTheRealCommandWithItsCommandAndMachine) {
  testing::TempDir dir;
  const fs::path out = dir / "benchmarks.md";
  const Outcome o = report("--binary " + std::string(VOXBENCH_BINARY) +
                           " --quick --poses 400 --only collision --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const std::string doc = slurp(out);
  for (const char* expected :
       {"| CPU |", "| commit |", "| cores |",
        "voxbench bench collision --map assets/maps/forest_gen_forest0.bt --poses 400",
        "| forest_gen_forest0 (assets/) | 0.10 m |", "| vox_nav_botanbot_f (assets/) |",
        "| uniform-yaw | uniform-se3 | near-yaw | near-se3 |"}) {
    EXPECT_NE(doc.find(expected), std::string::npos) << "no '" << expected << "' in\n" << doc;
  }
  EXPECT_EQ(doc.find("## Rendering"), std::string::npos) << "--only collision runs nothing else";
}

TEST(BenchReport, WritesTheMotionTableFromTheRealCommandWithAReducedCount) {
  testing::TempDir dir;
  const fs::path out = dir / "benchmarks.md";
  const Outcome o = report("--binary " + std::string(VOXBENCH_BINARY) +
                           " --quick --motions 400 --only motion --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const std::string doc = slurp(out);
  for (const char* expected :
       {"## Motion validation: step-by-step and fast",
        "voxbench bench motion --map assets/maps/forest_gen_forest0.bt --motions 400",
        "| vox_nav_botanbot_f (assets/) | SE2 |", "| vox_nav_botanbot_f (assets/) | REEDS |",
        "| checks/motion voxel step / fast |"}) {
    EXPECT_NE(doc.find(expected), std::string::npos) << "no '" << expected << "' in\n" << doc;
  }
  EXPECT_EQ(doc.find("## Collision checking"), std::string::npos) << "--only motion runs nothing else";
}

TEST(BenchReport, AMissingMotionRowFails) {
  testing::TempDir dir;
  const fs::path fake = dir / "voxbench";
  // `bench motion` output with the space header but without the validators' rows.
  std::ofstream(fake)
      << "#!/bin/sh\n"
         "echo 'SE2: 100 motions, 20.0 states each on average (the step-by-step count), 50.0% valid'\n"
         "echo 'disagreements: 0'\n";
  ::chmod(fake.c_str(), 0755);
  const fs::path out = dir / "benchmarks.md";
  const Outcome o = report("--binary " + fake.string() + " --quick --only motion --out " + out.string());
  EXPECT_EQ(o.code, 1) << o.output;
  EXPECT_NE(o.output.find("no SE2 step-by-step voxel row"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(BenchReport, WritesTheExplorerTableOfBothGlBackendsFromTheRealCommand) {
  testing::TempDir dir;
  const fs::path out = dir / "benchmarks.md";
  const Outcome o =
      report("--binary " + std::string(VOXBENCH_BINARY) + " --quick --only explore --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const std::string doc = slurp(out);
  for (const char* expected :
       {"## The explorer", "bench explore", "--gl egl --events 40", "--gl osmesa --events 40",
        "| GL | frame | frames/s | latency p50 |", "| egl | 1280x720 | **", "| osmesa | 1280x720 | **"}) {
    EXPECT_NE(doc.find(expected), std::string::npos) << "no '" << expected << "' in\n" << doc;
  }
  EXPECT_EQ(doc.find("## Collision"), std::string::npos) << "--only explore runs nothing else";
}

TEST(BenchReport, AMissingFigureFailsAndLeavesTheOldDocumentAsItWas) {
  testing::TempDir dir;
  const fs::path fake = dir / "voxbench";
  // A binary whose `bench collision` prints its header lines but no checks/s, ratio or disagreements.
  std::ofstream(fake) << "#!/bin/sh\n"
                         "echo 'map size:         1.0 x 1.0 x 1.0 m at 0.100 m, 5 occupied leaves'\n"
                         "echo 'box:              1.500 x 1.500 x 0.500 m'\n"
                         "echo 'voxel build:      1.0 ms'\n"
                         "echo 'voxel memory:     0.10 MiB'\n";
  ::chmod(fake.c_str(), 0755);
  const fs::path out = dir / "benchmarks.md";
  std::ofstream(out) << "the old tables\n";
  const Outcome o = report("--binary " + fake.string() + " --quick --only collision --out " + out.string());
  EXPECT_EQ(o.code, 1) << o.output;
  EXPECT_NE(o.output.find("no collision share"), std::string::npos)
      << "names the missing figure: " << o.output;
  EXPECT_NE(o.output.find("nothing was written"), std::string::npos) << o.output;
  EXPECT_EQ(slurp(out), "the old tables\n");
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 2) << "no temporary file is left beside the document";
}

}  // namespace
}  // namespace voxbench
