// `voxbench explore [RESULTS.db] [--map MAP] ...`: the interactive explorer, served to a
// browser over one port (HTTP + WebSocket), rendered headlessly on this machine.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "command.hpp"
#include "explore_data.hpp"
#include "gl_option.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/explore/server.hpp"
#include "voxbench/explore/window.hpp"

namespace voxbench::app {

explore::Dataset exploreDataset(const TrialSource& src, const std::filesystem::path& db) {
  explore::Dataset d;
  d.trials = src.data;
  std::error_code ec;
  d.mapPath = std::filesystem::absolute(src.mapPath, ec);
  if (!db.empty()) d.resultsPath = std::filesystem::absolute(db, ec);
  for (const auto& r : src.runs) {
    explore::RunMetrics m;
    m.planner = r.planner;
    m.space = r.space;
    m.problem = r.problemIndex;
    m.run = r.runIndex;
    m.status = plot::outcomeName(plot::outcomeOf(static_cast<int>(r.status)));
    m.timeS = r.time;
    m.metres = r.solved ? r.metricLength : NAN;
    m.normalized = r.normalizedLength > 0 ? r.normalizedLength : NAN;
    m.smoothness = r.solved ? r.smoothness : NAN;
    d.metrics.push_back(std::move(m));
  }
  for (const auto& space : src.data.spaces) d.charts[space] = spaceRuns(src, space);
  return d;
}

namespace {

struct ExploreArgs {
  std::string db, map, bind = "127.0.0.1", scenes;
  int port = 8080, maxTabs = 4;
  bool noToken = false, window = false;
  render::ContextBackend gl = render::ContextBackend::kAuto;
};

core::Status runExplore(const ExploreArgs& a) {
  auto loaded = loadExploreSource(a.db, a.map);
  if (!loaded) return loaded.error();
  TrialSource src = std::move(loaded.value());
  auto map = env::loadMap(src.mapPath);
  if (!map) return map.error();
  if (a.window) {
    explore::WindowOptions w;
    w.gl = a.gl;
    w.scenesDir = a.scenes;
    w.title = src.data.title;
    auto st = explore::runWindow(w, exploreDataset(src, a.db), map->tree(), [&](const std::string& gl) {
      std::printf("voxbench explore: %s in a window on %s\n", src.data.title.c_str(), gl.c_str());
      std::printf(
          "  drag to orbit, right- or shift-drag to pan, wheel to zoom, double-click to frame the map,\n"
          "  Ctrl+S saves the scene; close the window or Ctrl-C stops it.\n");
      std::fflush(stdout);
    });
    if (!st) return st.error();
    std::printf("voxbench explore: stopped\n");
    return {};
  }
  explore::ServerOptions o;
  o.bind = a.bind;
  o.port = a.port;
  o.maxTabs = a.maxTabs;
  o.scenesDir = a.scenes;
  o.gl = a.gl;
  if (!a.noToken) o.token = explore::makeToken();
  auto server = explore::Server::create(o, exploreDataset(src, a.db), map->tree());
  if (!server) return server.error();
  std::printf("voxbench explore: %s on %s\n", src.data.title.c_str(), (*server)->glDescription().c_str());
  std::printf("  open in a browser:  %s\n", (*server)->url().c_str());
  if (a.bind == "127.0.0.1" || a.bind == "::1") {
    std::printf("  from another machine: ssh -L %d:127.0.0.1:%d THIS_HOST, then open the URL there\n",
                (*server)->port(), (*server)->port());
  }
  std::printf("  Ctrl-C stops it.\n");
  std::fflush(stdout);
  (*server)->run();
  std::printf("voxbench explore: stopped\n");
  return {};
}

}  // namespace

void addExploreCommand(CLI::App& app, int& exitCode) {
  auto a = std::make_shared<ExploreArgs>();
  auto* cmd = app.add_subcommand(
      "explore", "Serve the interactive explorer of a results database or a map to a browser");
  cmd->add_option("results", a->db, "results database (opened read-only)");
  cmd->add_option("--map", a->map,
                  "map (.bt / .ot): alone, an OctoMap viewer; with a database, replaces its map");
  cmd->add_option("--port", a->port, "TCP port (0 = any free one)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--bind", a->bind, "address to listen on (loopback by default; reach it through ssh -L)")
      ->capture_default_str();
  addGlOption(cmd, a->gl);
  cmd->add_flag("--no-token", a->noToken,
                "serve without an access token (anyone who reaches the port gets in)");
  cmd->add_option("--scenes", a->scenes, "folder where \"Save scene\" also writes the scene scripts");
  cmd->add_flag("--window", a->window,
                "open a desktop window (GLFW) instead of serving a browser; needs a display");
  cmd->add_option("--max-tabs", a->maxTabs, "browser tabs served at once")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  cmd->callback([a, &exitCode] {
    if (auto st = runExplore(*a); !st) {
      printError("explore: " + st.error().describe());
      exitCode = kExitFailure;
      return;
    }
    exitCode = kExitOk;
  });
}

core::Result<TrialSource> loadExploreSource(const std::string& db, const std::string& map) {
  if (!db.empty()) return loadTrialData(db, map);
  if (map.empty()) {
    return core::Error{"give a results database (voxbench explore RESULTS.db) or a map (--map FILE.bt)"};
  }
  TrialSource src;
  src.mapPath = map;
  src.data.title = std::filesystem::path(map).filename().string();
  return src;
}

}  // namespace voxbench::app
