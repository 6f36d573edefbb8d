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

// The world section on a small generated world (--quick), updated alone into an older document:
// every phase's wall time and peak RSS, the other sections and the trailer kept.
TEST(BenchReport, UpdateReplacesOnlyTheWorldSectionWithEachPhasesWallTimeAndPeakRss) {
  testing::TempDir dir;
  const fs::path out = dir / "benchmarks.md";
  std::ofstream(out)
      << "# Benchmarks\n\nthe old header\n\n## Collision checking: FCL and the voxel checker\n\n"
         "the old collision table\n\n## A 1 x 1 m world\n\nthe stale world table\n\n"
         "The script took 9.9 min; load average at the end: 1 1 1.\n";
  const Outcome o = report("--binary " + std::string(VOXBENCH_BINARY) +
                           " --quick --only world --update --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const std::string doc = slurp(out);
  for (const char* expected :
       {"the old header", "the old collision table", "## A 200 x 100 m world",
        "This section alone was updated by", "| phase | command | wall | peak RSS |",
        "| world generation | `voxbench world --seed 1 --size 200x100", "| load + voxel checker |",
        "| load + FCL checker |", "| run (problem, ground truth, run) |", "Highest peak: **",
        "The script took 9.9 min"}) {
    EXPECT_NE(doc.find(expected), std::string::npos) << "no '" << expected << "' in\n" << doc;
  }
  EXPECT_EQ(doc.find("the stale world table"), std::string::npos) << doc;
  EXPECT_LT(doc.find("the old collision table"), doc.find("## A 200 x 100 m world"));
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

TEST(BenchReport, TheProtocolSectionsRunOnlyWhenNamedAndEarlierOnesAreKept) {
  testing::TempDir dir;
  const fs::path out = dir / "benchmarks.md";
  const std::string protocol =
      "## The paper's protocol\n\nRun 2026-01-01 00:00 UTC on elsewhere at commit abc1234.\n\n"
      "| space | runs |\n|---|---|\n| SE2 | 42.0 min |\n";
  const std::string world =
      "## The paper's findings in the paper world\n\nRun 2026-01-02 00:00 UTC at commit def5678.\n\n"
      "| finding | agrees |\n|---|---|\n| FMT* fails | yes |\n";
  std::ofstream(out) << "# Benchmarks\n\nold machine table\n\n## Process isolation\n\nold figures\n\n"
                     << protocol << "\n"
                     << world << "\nThe script took 300.0 min; load average at the end: 1 1 1.\n";
  // The default set leaves the protocol out: a run of another section keeps the earlier one as it was.
  const Outcome o = report("--binary " + std::string(VOXBENCH_BINARY) +
                           " --quick --poses 400 --only collision --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_EQ(o.output.find("paper-protocol"), std::string::npos) << "the protocol did not run: " << o.output;
  const std::string doc = slurp(out);
  EXPECT_NE(doc.find(protocol), std::string::npos) << doc;
  EXPECT_NE(doc.find(world), std::string::npos) << "the paper world's section is kept too: " << doc;
  EXPECT_NE(doc.find("## Collision checking"), std::string::npos) << doc;
  EXPECT_EQ(doc.find("old figures"), std::string::npos) << "sections that ran replace the old document";
  EXPECT_LT(doc.find(protocol), doc.find("The script took")) << doc;
}

TEST(BenchReport, AFailingProtocolLeavesTheDocumentAsItWas) {
  testing::TempDir dir;
  const fs::path fake = dir / "voxbench";
  // Its help works; every command fails.
  std::ofstream(fake) << "#!/bin/sh\ncase \"$*\" in *--help*) echo 'Subcommands:'; exit 0;; esac\nexit 3\n";
  ::chmod(fake.c_str(), 0755);
  const fs::path out = dir / "benchmarks.md";
  std::ofstream(out) << "the old tables\n";
  const Outcome o =
      report("--binary " + fake.string() + " --only protocol --protocol-epochs 1 --protocol-runs 1 " +
             "--protocol-spaces se2 --out " + out.string());
  EXPECT_EQ(o.code, 1) << o.output;
  EXPECT_NE(o.output.find("paper-protocol"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("nothing was written"), std::string::npos) << o.output;
  EXPECT_EQ(slurp(out), "the old tables\n");
}

}  // namespace
}  // namespace voxbench
