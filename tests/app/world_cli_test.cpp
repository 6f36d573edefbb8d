// `voxbench world`: two runs with one seed write the same bytes, another seed differs, and a
// world too large for memory is refused before it starts, with the estimate.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "../support/command.hpp"
#include "../support/synthetic_map.hpp"

namespace voxbench {
namespace {

using testing::Outcome;

Outcome run(const std::string& args) {
  return testing::runCommand(std::string(VOXBENCH_BINARY) + " " + args);
}

using testing::slurp;

TEST(WorldCli, TheSameSeedWritesTheSameBytesAndAnotherSeedDiffers) {
  testing::TempDir dir;
  const std::string common =
      " --size 20x20 --resolution 0.2 --houses 30 --trees 60 --lamps 60 --plants 20 --ramps 20";
  const Outcome a = run("world --seed 4" + common + " --out " + (dir / "a.bt").string());
  ASSERT_EQ(a.code, 0) << a.output;
  EXPECT_NE(a.output.find("objects: ramp "), std::string::npos) << a.output;
  ASSERT_EQ(run("world --seed 4" + common + " --out " + (dir / "b.bt").string()).code, 0);
  ASSERT_EQ(run("world --seed 5" + common + " --out " + (dir / "c.bt").string()).code, 0);
  const std::string ba = slurp(dir / "a.bt");
  EXPECT_GT(ba.size(), 1000u);
  EXPECT_EQ(ba, slurp(dir / "b.bt"));
  EXPECT_NE(ba, slurp(dir / "c.bt"));
  const Outcome info = run("info " + (dir / "a.bt").string());
  EXPECT_EQ(info.code, 0) << info.output;
  EXPECT_NE(info.output.find("resolution:      0.200 m"), std::string::npos) << info.output;
}

TEST(WorldCli, AWorldBeyondMemoryIsRefusedBeforeItStartsWithTheEstimate) {
  testing::TempDir dir;
  const Outcome o =
      run("world --size 1000x1000 --resolution 0.05 --max-memory 512 --out " + (dir / "w.bt").string());
  EXPECT_EQ(o.code, 1) << o.output;
  EXPECT_NE(o.output.find("error: a world of 1000 x 1000 m at 0.05 m needs about"), std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("--max-memory of 512 MiB"), std::string::npos) << o.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "w.bt"));
  const Outcome bad = run("world --size 20by20 --out " + (dir / "w.bt").string());
  EXPECT_EQ(bad.code, 1) << bad.output;
  EXPECT_NE(bad.output.find("--size: expected WIDTHxHEIGHT"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace voxbench
