// Fuzzes the scene-script reader: any text gives a script or an Error, never a crash. A parsed
// script is then validated against a registry with a widget of every kind (the explorer's
// kinds and ranges), and its animation patterns are expanded, as `voxbench scene` does before
// it renders anything.
#include <cstddef>
#include <cstdint>
#include <string>

#include "voxbench/ui/scene_script.hpp"
#include "voxbench/ui/widgets.hpp"

namespace {

voxbench::ui::WidgetRegistry registry() {
  voxbench::ui::WidgetRegistry w;
  w.addEnum("View/Camera/Mode", {"orbit", "top", "fit"}, 0);
  w.addFloat("View/Camera/Yaw", -60.0, -180.0, 180.0);
  w.addFloat("View/CutZ", 5.0, -2.0, 5.0);
  w.addBool("Layers/UI", false);
  w.addEnum("Trial/Space", {"SE2", "SE3"}, 0);
  w.addInt("Trial/Problem", 0, 0, 3);
  w.addInt("Trial/Run", -1, -1, 3);
  w.addBool("Trial/Planners/RRTstar", true);
  w.addFloat("Replay/Time", 1.0, 0.0, 1.0);
  return w;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto script = voxbench::ui::parseSceneScriptText(text, "fuzz.yaml", "/");
  if (!script) return 0;
  (void)voxbench::ui::validateSceneScript(*script, registry());
  for (const auto& step : script->steps) {
    if (step.kind != voxbench::ui::ScriptStep::Kind::kAnimate) continue;
    for (int k = 0; k < step.frames && k < 4; ++k) (void)voxbench::ui::frameFileName(step.out, k);
  }
  return 0;
}
