#pragma once
// voxbench::explore server: the interactive explorer served to a browser over one port.
//
// Index:
//   RunMetrics    - one stored run's figures for the metrics table (plain data).
//   Dataset       - what the explorer shows: ui::TrialData, the runs' metrics, the chart data
//                   of each space, and the map / results paths written into saved scenes.
//   ServerOptions - address, token, tab cap, scenes folder, GL backend, frame defaults.
//   makeToken()   - a random access token (32 hex digits from std::random_device).
//   Server        - HTTP and WebSocket on one port (Boost.Beast, one io_context thread) and one
//                   GL thread that renders every tab's frames.
//
// HTTP: GET /?token=T serves the page, GET /explore.js?token=T its script, GET /ws?token=T
// upgrades to the WebSocket of one tab. Only these embedded assets exist: no request reaches
// the file system. Every request needs the token (unless ServerOptions::token is empty); an
// upgrade whose Origin is not this server's is refused.
//
// Frames: a binary WebSocket message [u32 little-endian header length][header JSON][image].
// The header tells "seq" (the last client event the frame reflects), "kind" ("moving": JPEG
// while events arrive; "sharp": PNG, the rendered picture itself, once they stop), render and
// encode times, the camera, the widgets' values, the selected planner and, per drawn path, a
// pixel where a click picks it ("paths": planner -> [x, y], the one nearest the frame's centre).
// A tab gets a frame only when something changed; a tab that does not read gets only the newest
// frame when it reads again (nothing queues). Text messages to the tab: {"t":"widgets",...}
// once, {"t":"scene",...} after a save,
// {"t":"error","message":...} for a widget set that failed.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "voxbench/core/error.hpp"
#include "voxbench/plot/figure_data.hpp"
#include "voxbench/render/context.hpp"
#include "voxbench/ui/explorer.hpp"

namespace octomap {
class OcTree;
}

namespace voxbench::explore {

/// One run of the metrics table. NaN marks a figure that does not exist (no solution, no
/// ground truth).
struct RunMetrics {
  std::string planner, space;
  int problem = 0, run = 0;
  std::string status;       // "exact", "approximate", "none", "crash", "abort"
  double timeS = 0.0;       // time to the best solution (s)
  double metres = 0.0;      // path length in metres
  double normalized = 0.0;  // path length / ground truth length (%), NaN without ground truth
  double smoothness = 0.0;  // OMPL's smoothness, NaN when unsolved
};

/// The data of one explorer: the map itself is given to Server::create separately.
struct Dataset {
  ui::TrialData trials;
  std::vector<RunMetrics> metrics;
  std::map<std::string, plot::SpaceRuns> charts;  // by space name
  std::filesystem::path mapPath;                  // absolute; written into saved scenes
  std::filesystem::path resultsPath;              // absolute, or empty for a map alone
};

struct ServerOptions {
  std::string bind = "127.0.0.1";
  int port = 8080;                  // 0 = any free port (tests)
  std::string token;                // empty = no token required (--no-token)
  int maxTabs = 4;                  // open WebSocket tabs at once
  std::filesystem::path scenesDir;  // saved scenes are also written here when set
  render::ContextBackend gl = render::ContextBackend::kAuto;
  double maxMessagesPerSecond = 400.0;  // per tab, burst of one second's worth
  int movingQuality = 75;               // JPEG quality while the view moves
  int settleMs = 150;                   // no event for this long: send the sharp frame
  bool handleSignals = true;            // SIGINT / SIGTERM stop run()
};

/// 32 hex digits from std::random_device.
[[nodiscard]] std::string makeToken();

class Server {
 public:
  /// Binds the port and starts the GL thread with its context. Errors: the address or port
  /// cannot be bound (in use, not local), no GL context can be made.
  [[nodiscard]] static core::Result<std::unique_ptr<Server>> create(const ServerOptions& options,
                                                                    Dataset dataset,
                                                                    const octomap::OcTree& tree);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// The bound port (the chosen one when ServerOptions::port was 0).
  [[nodiscard]] int port() const noexcept;
  /// "http://127.0.0.1:8080/?token=..." (no query without a token).
  [[nodiscard]] std::string url() const;
  /// The GL context's platform and renderer, e.g. "egl surfaceless: llvmpipe (LLVM 15.0.6, 256 bits)".
  [[nodiscard]] std::string glDescription() const;
  /// Serves until stop() or (with handleSignals) SIGINT / SIGTERM, then closes every tab.
  void run();
  /// Makes run() return; safe from any thread.
  void stop();

  struct Impl;

 private:
  explicit Server(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace voxbench::explore
