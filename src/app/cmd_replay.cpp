// `voxbench replay DB --problem P --run R --out DIR`: pictures and an animation of a stored
// trial, from the results database only (nothing is re-planned).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "command.hpp"
#include "gl_option.hpp"
#include "trial_source.hpp"
#include "voxbench/bench/store.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/render/context.hpp"
#include "voxbench/render/renderer.hpp"
#include "voxbench/ui/explorer.hpp"
#include "voxbench/ui/scene_script.hpp"

namespace voxbench::app {

namespace {

struct ReplayArgs {
  std::string db, map, space, planners, out;
  int problem = 0, run = 0, frames = 30, width = 1280, height = 720;
  bool groundTruth = false, ui = false;
  std::string camera = "fit";
  double yaw = -60.0, pitch = 50.0;
  double cutZ = NAN;  // NaN: Explorer::suggestedCutZ()
  render::ContextBackend gl = render::ContextBackend::kAuto;
};

core::Status setWidget(ui::WidgetRegistry& w, const std::string& path, const ui::WidgetValue& v) {
  if (auto st = w.set(path, v); !st) return core::Error{"replay: " + st.error().message, st.error().details};
  return {};
}

core::Status runReplay(const ReplayArgs& a) {
  if (a.frames < 0) return core::Error{"--frames must be >= 0"};
  auto src = loadTrialData(a.db, a.map);
  if (!src) return src.error();
  ui::TrialData& d = src->data;
  const std::string space = a.space.empty() ? (d.spaces.empty() ? std::string() : d.spaces.front()) : a.space;
  if (std::find(d.spaces.begin(), d.spaces.end(), space) == d.spaces.end()) {
    std::string have;
    for (const auto& s : d.spaces) have += (have.empty() ? "" : ", ") + s;
    return core::Error{a.db + ": no state space '" + space + "'; spaces: " + (have.empty() ? "none" : have)};
  }
  // Missing problem or run: say what exists.
  std::set<int> problemsHere, runsHere;
  for (const auto& p : d.problems) {
    if (p.space == space) problemsHere.insert(p.index);
  }
  auto join = [](const std::set<int>& s) {
    std::string out;
    for (int i : s) out += (out.empty() ? "" : ", ") + std::to_string(i);
    return out.empty() ? std::string("none") : out;
  };
  if (!problemsHere.count(a.problem)) {
    return core::Error{a.db + ": no problem " + std::to_string(a.problem) + " in space " + space +
                       "; problems: " + join(problemsHere)};
  }
  std::vector<std::string> chosen;
  if (!a.planners.empty()) {
    std::stringstream ss(a.planners);
    std::string p;
    while (std::getline(ss, p, ',')) {
      if (std::find(d.planners.begin(), d.planners.end(), p) == d.planners.end()) {
        std::string have;
        for (const auto& q : d.planners) have += (have.empty() ? "" : ", ") + q;
        return core::Error{a.db + ": no planner '" + p + "'; planners: " + have};
      }
      chosen.push_back(p);
    }
  }
  for (const auto& r : d.runs) {
    if (r.space == space && r.problem == a.problem &&
        (chosen.empty() || std::find(chosen.begin(), chosen.end(), r.planner) != chosen.end())) {
      runsHere.insert(r.run);
    }
  }
  if (!runsHere.count(a.run)) {
    return core::Error{a.db + ": no run " + std::to_string(a.run) + " of problem " +
                       std::to_string(a.problem) + " in space " + space +
                       (chosen.empty() ? "" : " for " + a.planners) + "; runs: " + join(runsHere)};
  }

  auto map = env::loadMap(src->mapPath);
  if (!map) return map.error();
  auto context = render::createContext(glContextOptions(a.gl));
  if (!context) return context.error();
  auto renderer = render::Renderer::create(**context);
  if (!renderer) return renderer.error();
  auto explorer = ui::Explorer::create(**renderer, map->tree(), d);
  if (!explorer) return explorer.error();
  ui::Explorer& e = **explorer;
  ui::WidgetRegistry& w = e.widgets();
  for (const auto& [path, value] : std::vector<std::pair<std::string, ui::WidgetValue>>{
           {"Trial/Space", space},
           {"Trial/Problem", static_cast<long long>(a.problem)},
           {"Trial/Run", static_cast<long long>(a.run)},
           {"Trial/GroundTruth", a.groundTruth},
           {"Layers/UI", a.ui},
           {"View/Camera/Mode", a.camera},
           {"View/Camera/Yaw", a.yaw},
           {"View/Camera/Pitch", a.pitch}}) {
    if (auto st = setWidget(w, path, value); !st) return st;
  }
  if (!chosen.empty()) {
    for (const auto& p : d.planners) {
      const bool on = std::find(chosen.begin(), chosen.end(), p) != chosen.end();
      if (auto st = setWidget(w, "Trial/Planners/" + p, on); !st) return st;
    }
  }
  auto runs = e.selectedRuns();
  if (!runs) return core::Error{a.db + ": " + runs.error().message};
  if (auto st = setWidget(w, "View/CutZ", std::isnan(a.cutZ) ? e.suggestedCutZ() : a.cutZ); !st) return st;

  std::error_code ec;
  const std::filesystem::path out(a.out);
  std::filesystem::create_directories(out / "frames", ec);
  if (ec) return core::Error{"cannot create " + (out / "frames").string() + ": " + ec.message()};
  char name[128];
  std::snprintf(name, sizeof name, "replay_%s_p%d_r%d.png", space.c_str(), a.problem, a.run);
  auto still = e.render(a.width, a.height);
  if (!still) return still.error();
  if (auto st = render::writePng(*still, out / name); !st) return st;
  std::printf("wrote %s\n", (out / name).c_str());
  if (a.frames > 0) {
    if (auto st = setWidget(w, "Replay/Robot", true); !st) return st;
    for (int k = 0; k < a.frames; ++k) {
      const double t = a.frames == 1 ? 1.0 : static_cast<double>(k) / (a.frames - 1);
      if (auto st = setWidget(w, "Replay/Time", t); !st) return st;
      auto frame = e.render(a.width, a.height);
      if (!frame) return frame.error();
      const auto file = out / ui::frameFileName("frames/%04d.png", k);
      if (auto st = render::writePng(*frame, file); !st) return st;
    }
    std::printf("wrote %d frames to %s\n", a.frames, (out / "frames").c_str());
  }
  return {};
}

}  // namespace

void addReplayCommand(CLI::App& app, int& exitCode) {
  auto a = std::make_shared<ReplayArgs>();
  auto* cmd = app.add_subcommand(
      "replay", "Render a stored trial's paths and an animation of the robot (no re-planning)");
  addGlOption(cmd, a->gl);
  cmd->add_option("db", a->db, "results database")->required();
  cmd->add_option("--problem", a->problem, "problem index")->required();
  cmd->add_option("--run", a->run, "run index")->required();
  cmd->add_option("--space", a->space, "state space (default: the first stored)");
  cmd->add_option("--planners", a->planners, "comma-separated planners to show (default: all)");
  cmd->add_option("--out", a->out, "output folder")->required();
  cmd->add_option("--frames", a->frames, "animation frames (0 = none)")->capture_default_str();
  cmd->add_option("--width", a->width, "image width")->capture_default_str();
  cmd->add_option("--height", a->height, "image height")->capture_default_str();
  cmd->add_option("--map", a->map, "map file (default: the database's vb_meta map)");
  cmd->add_option("--camera", a->camera, "fit | orbit | top")->capture_default_str();
  cmd->add_option("--yaw", a->yaw, "camera yaw, degrees")->capture_default_str();
  cmd->add_option("--pitch", a->pitch, "camera pitch, degrees")->capture_default_str();
  cmd->add_option("--cut-z", a->cutZ, "hide voxels above this height (m); default: 0.5 m above the paths");
  cmd->add_flag("--ground-truth", a->groundTruth, "also draw the ground-truth path");
  cmd->add_flag("--ui", a->ui, "draw the explorer's widget panels");
  cmd->callback([a, &exitCode] {
    if (auto st = runReplay(*a); !st) {
      printError("replay: " + st.error().describe());
      exitCode = kExitFailure;
      return;
    }
    exitCode = kExitOk;
  });
}

}  // namespace voxbench::app
