// `voxbench scene SCRIPT.yaml [--out DIR]`: runs a scene script (widget settings, snapshots,
// animations) on a map or a results database, headless.
#include <cstdio>
#include <filesystem>

#include "command.hpp"
#include "trial_source.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/render/context.hpp"
#include "voxbench/render/renderer.hpp"
#include "voxbench/ui/explorer.hpp"
#include "voxbench/ui/scene_script.hpp"

namespace voxbench::app {
namespace {

struct SceneArgs {
  std::string script, out = ".";
};

core::Status runScene(const SceneArgs& a) {
  auto script = ui::parseSceneScript(a.script);
  if (!script) return script.error();
  TrialSource src;
  if (!script->results.empty()) {
    auto loaded = loadTrialData(script->results, script->map);
    if (!loaded) return loaded.error();
    src = std::move(loaded.value());
  } else {
    src.mapPath = script->map;
    src.data.title = script->map.filename().string();
  }
  if (!script->title.empty()) src.data.title = script->title;
  auto map = env::loadMap(src.mapPath);
  if (!map) return map.error();
  auto context = render::createContext();
  if (!context) return context.error();
  auto renderer = render::Renderer::create(**context);
  if (!renderer) return renderer.error();
  auto explorer = ui::Explorer::create(**renderer, map->tree(), std::move(src.data));
  if (!explorer) return explorer.error();
  ui::Explorer& e = **explorer;
  auto written = ui::runSceneScript(
      *script, e.widgets(), [&](int w, int h) { return e.render(w, h); }, a.out);
  if (!written) return written.error();
  for (const auto& f : *written) std::printf("wrote %s\n", f.c_str());
  return {};
}

}  // namespace

void addSceneCommand(CLI::App& app, int& exitCode) {
  auto a = std::make_shared<SceneArgs>();
  auto* cmd =
      app.add_subcommand("scene", "Run a scene script: set explorer widgets, write snapshots and animations");
  cmd->add_option("script", a->script, "scene script (YAML; see configs/scenes/)")->required();
  cmd->add_option("--out", a->out, "folder the script's output paths are relative to")->capture_default_str();
  cmd->callback([a, &exitCode] {
    if (auto st = runScene(*a); !st) {
      printError("scene: " + st.error().describe());
      exitCode = kExitFailure;
      return;
    }
    exitCode = kExitOk;
  });
}

}  // namespace voxbench::app
