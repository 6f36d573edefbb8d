// core: seeds, durations, progress output.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <thread>

#include "voxbench/core/progress.hpp"
#include "voxbench/core/seed.hpp"

namespace voxbench::core {
namespace {

TEST(Seeds, DerivedSeedsDependOnEveryTagAndNotOnCallOrder) {
  const auto a = deriveSeed(42, {1, 2, 3});
  EXPECT_EQ(a, deriveSeed(42, {1, 2, 3}));
  EXPECT_NE(a, deriveSeed(43, {1, 2, 3}));
  EXPECT_NE(a, deriveSeed(42, {1, 2, 4}));
  EXPECT_NE(a, deriveSeed(42, {2, 1, 3})) << "tags are a path, not a set";
  EXPECT_NE(deriveSeed(42, {0}), deriveSeed(42, {}));
  EXPECT_EQ(hashName("RRTstar"), hashName("RRTstar"));
  EXPECT_NE(hashName("RRTstar"), hashName("RRTsharp"));
}

TEST(Durations, FormatAsHoursMinutesOrSeconds) {
  EXPECT_EQ(formatDuration(12.4), "12s");
  EXPECT_EQ(formatDuration(185), "3m05s");
  EXPECT_EQ(formatDuration(3720), "1h02m");
  EXPECT_EQ(formatDuration(-1), "?");
}

std::string readAll(std::FILE* f) {
  std::rewind(f);
  std::string out;
  char buf[512];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  return out;
}

TEST(Progress, WritesPlainLinesWithAnEtaWhenNotATerminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Progress p(f, 10.0);
    EXPECT_FALSE(p.isTerminal());
    EXPECT_LT(p.etaSeconds(), 0) << "unknown before any work is done";
    p.setLabel("SE2 problem 1/2");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    p.advance(5.0);
    EXPECT_GT(p.etaSeconds(), 0.0);
    EXPECT_LT(p.etaSeconds(), 5.0);
    p.message("ground truth 33 m");
    p.advance(5.0);
    p.finish();
  }
  const std::string text = readAll(f);
  std::fclose(f);
  EXPECT_NE(text.find("progress 0%"), std::string::npos) << text;
  EXPECT_NE(text.find("SE2 problem 1/2"), std::string::npos);
  EXPECT_NE(text.find("ground truth 33 m\n"), std::string::npos);
  EXPECT_NE(text.find("progress 100%"), std::string::npos) << text;
  EXPECT_NE(text.find("finished in"), std::string::npos);
  EXPECT_EQ(text.find('\r'), std::string::npos) << "no carriage returns in a log file";
}

TEST(Progress, ResumedWorkCountsInTheBarButNotInTheRate) {
  Progress p(nullptr, 100.0, 90.0);
  EXPECT_DOUBLE_EQ(p.done(), 90.0);
  EXPECT_LT(p.etaSeconds(), 0) << "no fresh work yet, so no rate";
}

}  // namespace
}  // namespace voxbench::core
