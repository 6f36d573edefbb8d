// Scene scripts and the widget registry (no GL): parsing, validation errors with file:line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "voxbench/ui/explorer.hpp"
#include "voxbench/ui/scene_script.hpp"
#include "voxbench/ui/widgets.hpp"

namespace voxbench::ui {
namespace {

WidgetRegistry registry() {
  WidgetRegistry w;
  w.addEnum("View/Camera/Mode", {"fit", "orbit", "top"}, 0);
  w.addFloat("View/Camera/Yaw", -60.0, -180.0, 180.0);
  w.addBool("Layers/UI", false);
  w.addInt("Trial/Problem", 0, 0, 1);
  w.addFloat("Replay/Time", 1.0, 0.0, 1.0);
  return w;
}

core::Status check(const std::string& text) {
  auto s = parseSceneScriptText(text, "s.yaml", "/tmp");
  if (!s) return s.error();
  return validateSceneScript(*s, registry());
}

// yaml-cpp 0.7 loops on some malformed text (tests/data/yaml_cpp_loops.yaml, found by the config
// fuzzer); a scene script goes through the same guard as a config and is refused, naming the line.
TEST(SceneScript, TextOnWhichTheYamlParserLoopsIsRefusedNamingTheLine) {
  for (const std::string& text : {std::string("!,"), std::string("width: 3\n\"\",")}) {
    auto s = parseSceneScriptText(text, "s.yaml", "/tmp");
    ASSERT_FALSE(s.ok()) << text;
    EXPECT_NE(s.error().describe().find("s.yaml:"), std::string::npos) << s.error().describe();
  }
  std::ifstream in(std::string(VOXBENCH_TEST_DATA_DIR) + "/yaml_cpp_loops.yaml", std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto s = parseSceneScriptText(text, "s.yaml", "/tmp");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().describe().find("s.yaml:17: YAML syntax error: the YAML reader (yaml-cpp 0.7) loops"),
            std::string::npos)
      << s.error().describe();
}

TEST(SceneScript, ATitleWithQuotesAndCommasIsText) {
  auto s = parseSceneScriptText("map: m.bt\ntitle: Figure 3 \"RRT*\", SE2 [left], {b}\n", "s.yaml", "/tmp");
  ASSERT_TRUE(s.ok()) << s.error().describe();
  EXPECT_EQ(s->title, "Figure 3 \"RRT*\", SE2 [left], {b}");
}

TEST(SceneScript, AValidScriptParsesItsStepsAndResolvesPathsAgainstItsFolder) {
  auto s = parseSceneScriptText(
      "results: ../data/small.db\nwidth: 480\nheight: 270\nsteps:\n  - set: {View/Camera/Yaw: 30, Layers/UI: "
      "true}\n"
      "  - snapshot: a.png\n  - animate: {widget: Replay/Time, from: 0, to: 1, frames: 3, out: "
      "\"f/%04d.png\"}\n",
      "s.yaml", "/work/x/scenes");
  ASSERT_TRUE(s) << s.error().describe();
  EXPECT_EQ(s->results, "/work/x/data/small.db");
  EXPECT_EQ(s->width, 480);
  ASSERT_EQ(s->steps.size(), 3u);
  EXPECT_EQ(s->steps[0].settings.size(), 2u);
  EXPECT_EQ(s->steps[0].settings[0].line, 5);
  EXPECT_EQ(s->steps[2].frames, 3);
  EXPECT_TRUE(validateSceneScript(*s, registry()));
}

TEST(SceneScript, AnUnknownWidgetPathIsAnErrorWithItsLineThatListsTheValidPaths) {
  const auto st = check("map: m.bt\nsteps:\n  - set:\n      View/Camera/Yw: 30\n");
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("s.yaml:4: unknown widget 'View/Camera/Yw'"), std::string::npos)
      << st.error().describe();
  const std::string all = st.error().describe();
  EXPECT_NE(all.find("View/Camera/Yaw: float in [-180, 180]"), std::string::npos) << all;
  EXPECT_NE(all.find("Layers/UI: bool"), std::string::npos) << all;
}

TEST(SceneScript, AWrongValueTypeIsAnErrorNamingTheExpectedType) {
  const auto st = check("map: m.bt\nsteps:\n  - set: {Layers/UI: 3}\n");
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("s.yaml:3: Layers/UI: expected bool"), std::string::npos)
      << st.error().message;
  const auto st2 = check("map: m.bt\nsteps:\n  - set: {View/Camera/Mode: sideways}\n");
  ASSERT_FALSE(st2);
  EXPECT_NE(st2.error().message.find("one of fit, orbit, top"), std::string::npos) << st2.error().message;
}

TEST(SceneScript, AnOutOfRangeValueIsAnErrorWithTheRangeAndLine) {
  const auto st = check("map: m.bt\nsteps:\n  - snapshot: a.png\n  - set: {View/Camera/Yaw: 400}\n");
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find(
                "s.yaml:4: View/Camera/Yaw: 400 is out of range: expected float in [-180, 180]"),
            std::string::npos)
      << st.error().message;
  const auto st2 = check(
      "map: m.bt\nsteps:\n  - animate: {widget: Replay/Time, from: 0, to: 2, frames: 3, out: a%d.png}\n");
  ASSERT_FALSE(st2);
  EXPECT_NE(st2.error().message.find("s.yaml:3: animate: Replay/Time: 2 is out of range"), std::string::npos)
      << st2.error().message;
}

TEST(SceneScript, UnknownKeysStepsAndBadFramePatternsAreErrorsWithLines) {
  auto a = parseSceneScriptText("map: m.bt\nsize: 3\n", "s.yaml", "/tmp");
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().message.find("s.yaml:2: unknown key 'size'"), std::string::npos) << a.error().message;
  auto b = parseSceneScriptText("map: m.bt\nsteps:\n  - shoot: a.png\n", "s.yaml", "/tmp");
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("s.yaml:3: unknown step 'shoot'"), std::string::npos) << b.error().message;
  auto c = parseSceneScriptText("map: m.bt\nsteps:\n  - animate: {widget: Replay/Time, out: frames.png}\n",
                                "s.yaml", "/tmp");
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("must contain exactly one %d"), std::string::npos) << c.error().message;
  auto d = parseSceneScriptText("steps: []\n", "s.yaml", "/tmp");
  ASSERT_FALSE(d);
  EXPECT_NE(d.error().message.find("results: DB"), std::string::npos);
  const auto e =
      check("map: m.bt\nsteps:\n  - animate: {widget: Layers/UI, from: 0, to: 1, frames: 2, out: a%d.png}\n");
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("only int and float widgets animate"), std::string::npos);
}

TEST(SceneScript, RunningAScriptSetsWidgetsAndShootsEveryFrameInOrder) {
  auto s = parseSceneScriptText(
      "map: m.bt\nwidth: 16\nheight: 16\nsteps:\n  - set: {Trial/Problem: 1}\n  - snapshot: a.png\n"
      "  - animate: {widget: Replay/Time, from: 0, to: 1, frames: 3, out: \"f/%02d.png\"}\n",
      "s.yaml", "/tmp");
  ASSERT_TRUE(s);
  WidgetRegistry w = registry();
  std::vector<double> times;
  const auto dir = std::filesystem::temp_directory_path() / "voxbench-script-test";
  auto written = runSceneScript(
      *s, w,
      [&](int width, int height) -> core::Result<render::Image> {
        times.push_back(w.getFloat("Replay/Time"));
        return render::Image(width, height);
      },
      dir);
  ASSERT_TRUE(written) << written.error().describe();
  ASSERT_EQ(written->size(), 4u);
  EXPECT_EQ((*written)[3], dir / "f/02.png");
  EXPECT_EQ(w.getInt("Trial/Problem"), 1);
  EXPECT_EQ(times, (std::vector<double>{1.0, 0.0, 0.5, 1.0}));
  std::filesystem::remove_all(dir);
}

TEST(ArcLengthPose, HalfTheArcLengthOfAnLShapedPathIsItsCorner) {
  const std::vector<core::Pose> path{{0, 0, 0, 0, 0, 0}, {2, 0, 0, 0, 0, 0}, {2, 2, 0, 0, 0, 1.5}};
  const core::Pose mid = arcLengthPose(path, 0.5);
  EXPECT_NEAR(mid.x, 2.0, 1e-12);
  EXPECT_NEAR(mid.y, 0.0, 1e-12);
  const core::Pose q = arcLengthPose(path, 0.75);
  EXPECT_NEAR(q.y, 1.0, 1e-12);
  EXPECT_NEAR(q.yaw, 0.75, 1e-12);
  EXPECT_EQ(arcLengthPose(path, 2.0), path.back());
}

TEST(ArcLengthPose, InterpolatesRollAndPitchBetweenTiltedPoses) {
  // A terrain trial's stored poses: climbing (front up, pitch < 0) onto a side slope (roll).
  const std::vector<core::Pose> path{{0, 0, 0.5, 0.0, -0.2, 0.0}, {4, 0, 1.5, 0.1, 0.0, 0.0}};
  const core::Pose q = arcLengthPose(path, 0.25);
  EXPECT_NEAR(q.x, 1.0, 1e-12);
  EXPECT_NEAR(q.z, 0.75, 1e-12);
  EXPECT_NEAR(q.roll, 0.025, 1e-12);
  EXPECT_NEAR(q.pitch, -0.15, 1e-12);
  const core::Pose mid = arcLengthPose(path, 0.5);
  EXPECT_NEAR(mid.roll, 0.05, 1e-12);
  EXPECT_NEAR(mid.pitch, -0.1, 1e-12);
  EXPECT_EQ(arcLengthPose(path, 1.0), path.back());
}

}  // namespace
}  // namespace voxbench::ui
