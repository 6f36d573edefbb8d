// explore: the tab protocol's decoding and the saved scene script (pure, no GL).
#include <gtest/gtest.h>

#include "voxbench/explore/protocol.hpp"
#include "voxbench/explore/scene_export.hpp"
#include "voxbench/ui/scene_script.hpp"

namespace voxbench::explore {
namespace {

TEST(Protocol, DecodesEachKind) {
  auto down = parseClientMessage(R"({"t":"down","seq":3,"x":10.5,"y":20,"b":2,"shift":true})");
  ASSERT_TRUE(down) << down.error().describe();
  EXPECT_EQ(down->kind, ClientEvent::Kind::kDown);
  EXPECT_EQ(down->seq, 3);
  EXPECT_DOUBLE_EQ(down->x, 10.5);
  EXPECT_EQ(down->button, 2);
  EXPECT_TRUE(down->shift);
  auto set = parseClientMessage(R"({"t":"set","seq":1,"path":"Replay/Time","value":0.25})");
  ASSERT_TRUE(set);
  EXPECT_EQ(set->path, "Replay/Time");
  EXPECT_DOUBLE_EQ(std::get<double>(set->value), 0.25);
  auto flag = parseClientMessage(R"({"t":"set","seq":1,"path":"Layers/UI","value":false})");
  ASSERT_TRUE(flag);
  EXPECT_FALSE(std::get<bool>(flag->value));
  auto size = parseClientMessage(R"({"t":"size","seq":0,"w":1280,"h":720})");
  ASSERT_TRUE(size);
  EXPECT_EQ(size->width, 1280);
  EXPECT_EQ(size->height, 720);
  for (const char* ok :
       {R"({"t":"save","seq":9})", R"({"t":"play","seq":9,"on":false})",
        R"({"t":"key","seq":1,"key":"ArrowLeft","down":true})", R"({"t":"text","seq":1,"text":"a"})",
        R"({"t":"wheel","seq":1,"x":0,"y":0,"dy":-120})", R"({"t":"dbl","seq":1,"x":0,"y":0})"}) {
    EXPECT_TRUE(parseClientMessage(ok)) << ok;
  }
}

TEST(Protocol, RejectsWhatIsWrongAndSaysWhat) {
  const std::pair<const char*, const char*> cases[] = {
      {"{nope", "not JSON"},
      {"[1,2]", "object"},
      {R"({"seq":1})", "\"t\""},
      {R"({"t":"fly","seq":1})", "unknown message type \"fly\""},
      {R"({"t":"move","seq":-1,"x":1,"y":1})", "\"seq\""},
      {R"({"t":"move","seq":1,"x":"a","y":1})", "\"x\" must be a number"},
      {R"({"t":"move","seq":1,"y":1})", "missing \"x\""},
      {R"({"t":"down","seq":1,"x":1,"y":1,"b":7})", "\"b\""},
      {R"({"t":"size","seq":1,"w":100000,"h":10})", "\"w\""},
      {R"({"t":"set","seq":1,"path":"A","value":[1]})", "\"value\""},
      {R"({"t":"text","seq":1,"text":"aaaaaaaaaaaaaaaaaaaaaaaa"})", "longer than 16"},
  };
  for (auto [text, expected] : cases) {
    auto e = parseClientMessage(text);
    ASSERT_FALSE(e) << text;
    EXPECT_NE(e.error().message.find(expected), std::string::npos) << text << " -> " << e.error().message;
  }
  const std::string big(kMaxMessageBytes + 1, ' ');
  auto e = parseClientMessage(big);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("over the limit"), std::string::npos);
}

TEST(SceneExport, WritesEveryWidgetAndParsesBackToTheSameValues) {
  ui::WidgetRegistry w;
  w.addEnum("View/Camera/Mode", {"fit", "orbit", "top"}, 1);
  w.addFloat("View/Camera/Yaw", 0.1 + 0.2, -180, 180);
  w.addInt("Trial/Problem", 2, 0, 5);
  w.addBool("Trial/Planners/RRT*", false);
  w.addFloat("View/Camera/PanX", -3, -100, 100).hidden = true;
  const std::string text =
      sceneScriptText(w, {"/maps/a \"b\".bt", "/r/x.db", "x.db"}, 640, 360, "explore-1.png");
  auto script = ui::parseSceneScriptText(text, "saved.yaml", "/");
  ASSERT_TRUE(script) << script.error().describe() << "\n" << text;
  EXPECT_EQ(script->map, "/maps/a \"b\".bt");
  EXPECT_EQ(script->results, "/r/x.db");
  EXPECT_EQ(script->width, 640);
  EXPECT_EQ(script->height, 360);
  EXPECT_EQ(script->title, "x.db");
  ui::WidgetRegistry other;
  other.addEnum("View/Camera/Mode", {"fit", "orbit", "top"}, 0);
  other.addFloat("View/Camera/Yaw", 50, -180, 180);
  other.addInt("Trial/Problem", 0, 0, 5);
  other.addBool("Trial/Planners/RRT*", true);
  other.addFloat("View/Camera/PanX", 0, -100, 100);
  ASSERT_EQ(script->steps.size(), 2u);
  for (const auto& s : script->steps[0].settings) ASSERT_TRUE(other.set(s.path, s.value)) << s.path;
  EXPECT_EQ(other.getEnum("View/Camera/Mode"), "orbit");
  EXPECT_EQ(other.getFloat("View/Camera/Yaw"), 0.1 + 0.2) << "floats must round-trip exactly";
  EXPECT_EQ(other.getInt("Trial/Problem"), 2);
  EXPECT_FALSE(other.getBool("Trial/Planners/RRT*"));
  EXPECT_EQ(other.getFloat("View/Camera/PanX"), -3.0);
  EXPECT_EQ(script->steps[1].out, "explore-1.png");
}

}  // namespace
}  // namespace voxbench::explore
