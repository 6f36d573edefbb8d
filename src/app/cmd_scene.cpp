// `voxbench scene SCRIPT.yaml [--out DIR]`: runs a scene script (widget settings, snapshots,
// animations) on a map or a results database, headless.
#include <cstdio>
#include <filesystem>

#include "command.hpp"
#include "explore_data.hpp"
#include "gl_option.hpp"
#include "trial_source.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/explore/panels.hpp"
#include "voxbench/render/context.hpp"
#include "voxbench/render/renderer.hpp"
#include "voxbench/ui/explorer.hpp"
#include "voxbench/ui/scene_script.hpp"

namespace voxbench::app {
namespace {

struct SceneArgs {
  std::string script, out = ".";
  render::ContextBackend gl = render::ContextBackend::kAuto;
};

core::Status runScene(const SceneArgs& a) {
  auto script = ui::parseSceneScript(a.script);
  if (!script) return script.error();
  TrialSource src;
  explore::Dataset dataset;
  if (!script->results.empty()) {
    auto loaded = loadTrialData(script->results, script->map);
    if (!loaded) return loaded.error();
    src = std::move(loaded.value());
    dataset = exploreDataset(src, script->results);
  } else {
    src.mapPath = script->map;
    src.data.title = script->map.filename().string();
  }
  if (!script->title.empty()) src.data.title = script->title;
  auto map = env::loadMap(src.mapPath);
  if (!map) return map.error();
  auto context = render::createContext(glContextOptions(a.gl));
  if (!context) return context.error();
  auto renderer = render::Renderer::create(**context);
  if (!renderer) return renderer.error();
  auto explorer = ui::Explorer::create(**renderer, map->tree(), std::move(src.data));
  if (!explorer) return explorer.error();
  ui::Explorer& e = **explorer;
  // The explorer's analysis panels exist in scripts that set one of their widgets (as saved
  // by `voxbench explore`); other scripts keep their panels as before.
  bool analysis = false;
  for (const auto& step : script->steps) {
    for (const auto& setting : step.settings) {
      analysis = analysis || setting.path == "Layers/Metrics" || setting.path == "Layers/Charts" ||
                 setting.path == "Trial/Selected";
    }
  }
  if (analysis) {
    explore::addAnalysisWidgets(e.widgets(), e.data().planners);
    e.setPanelHook(
        [&](ui::Overlay& o, int w, int h) { explore::drawAnalysisPanels(o, e.widgets(), dataset, w, h); });
  }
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
  addGlOption(cmd, a->gl);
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
