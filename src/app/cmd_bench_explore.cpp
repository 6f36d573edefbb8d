// `voxbench bench explore [RESULTS.db] [--map MAP]`: drives one explorer tab over loopback with
// a scripted orbit drag and prints frames per second, event-to-frame latency (frames are tagged
// with the last event they reflect), render and encode times, and the idle CPU.
#include <sys/resource.h>

#include <algorithm>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "command.hpp"
#include "explore_data.hpp"
#include "gl_option.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/explore/server.hpp"

namespace voxbench::app {
namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;
using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

struct BenchExploreArgs {
  std::string db, map;
  int width = 1280, height = 720, events = 200, intervalMs = 16;
  double idleSeconds = 3.0;
  render::ContextBackend gl = render::ContextBackend::kAuto;
};

double processCpuSeconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t i =
      std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(p * v.size())) - (p > 0 ? 1 : 0));
  return v[i];
}

struct Received {
  Clock::time_point at;
  long long seq;
  std::string kind;
  double renderMs, encodeMs;
};

// A blocking tab: one thread writes events on a timer while async reads record every frame.
class BenchClient {
 public:
  explicit BenchClient(int port) : ws_(ioc_) {
    tcp::resolver resolver(ioc_);
    net::connect(ws_.next_layer(), resolver.resolve("127.0.0.1", std::to_string(port)));
    port_ = port;
  }

  core::Status handshake(const std::string& token) {
    beast::error_code ec;
    ws_.handshake("127.0.0.1:" + std::to_string(port_), "/ws?token=" + token, ec);
    if (ec) return core::Error{"WebSocket handshake failed: " + ec.message()};
    return {};
  }

  void send(json j) {
    j["seq"] = ++seq_;
    sentAt_[seq_] = Clock::now();
    ws_.text(true);
    ws_.write(net::buffer(j.dump()));
  }

  // Reads until `until` returns true for a frame or `timeout` passes.
  core::Status readUntil(const std::function<bool(const Received&)>& until, double timeoutS) {
    const auto deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeoutS));
    for (;;) {
      if (Clock::now() > deadline)
        return core::Error{"no frame came within " + std::to_string(timeoutS) + " s"};
      beast::flat_buffer buf;
      beast::error_code ec;
      ws_.read(buf, ec);
      if (ec) return core::Error{"reading a frame: " + ec.message()};
      if (ws_.got_text()) continue;
      const std::string data = beast::buffers_to_string(buf.data());
      if (data.size() < 4) continue;
      std::uint32_t n = 0;
      for (int i = 0; i < 4; ++i)
        n |= static_cast<std::uint32_t>(static_cast<unsigned char>(data[i])) << (8 * i);
      const json h = json::parse(data.substr(4, n));
      Received r{Clock::now(), h["seq"].get<long long>(), h["kind"].get<std::string>(),
                 h["renderMs"].get<double>(), h["encodeMs"].get<double>()};
      frames_.push_back(r);
      if (until(r)) return {};
    }
  }

  long long seq() const { return seq_; }
  const std::vector<Received>& frames() const { return frames_; }
  const std::map<long long, Clock::time_point>& sentAt() const { return sentAt_; }
  websocket::stream<tcp::socket>& stream() { return ws_; }

 private:
  net::io_context ioc_;
  websocket::stream<tcp::socket> ws_;
  int port_ = 0;
  long long seq_ = 0;
  std::map<long long, Clock::time_point> sentAt_;
  std::vector<Received> frames_;
};

core::Status runBenchExplore(const BenchExploreArgs& a) {
  auto loaded = loadExploreSource(a.db, a.map);
  if (!loaded) return loaded.error();
  TrialSource src = std::move(loaded.value());
  auto map = env::loadMap(src.mapPath);
  if (!map) return map.error();
  explore::ServerOptions o;
  o.port = 0;
  o.gl = a.gl;
  o.token = explore::makeToken();
  o.handleSignals = false;
  o.maxMessagesPerSecond = 2000;
  auto server = explore::Server::create(o, exploreDataset(src, a.db), map->tree());
  if (!server) return server.error();
  explore::Server& srv = **server;
  std::thread serving([&srv] { srv.run(); });
  struct Stop {
    explore::Server& s;
    std::thread& t;
    ~Stop() {
      s.stop();
      t.join();
    }
  } stop{srv, serving};

  std::printf("bench explore: %s, %dx%d, %s\n", src.data.title.c_str(), a.width, a.height,
              srv.glDescription().c_str());
  BenchClient c(srv.port());
  if (auto st = c.handshake(o.token); !st) return st;
  c.send({{"t", "size"}, {"w", a.width}, {"h", a.height}});
  const auto t0 = Clock::now();
  if (auto st = c.readUntil([](const Received& r) { return r.kind == "sharp"; }, 120); !st) return st;
  std::printf("first frame:      %.0f ms (mesh, shaders, a settled PNG frame)\n",
              std::chrono::duration<double, std::milli>(c.frames().front().at - t0).count());

  // The drag: press in the middle, `events` moves every intervalMs (a browser's pointer rate),
  // while a second thread reads the frames.
  const std::size_t before = c.frames().size();
  const double cx = a.width / 2.0, cy = a.height / 2.0;
  c.send({{"t", "down"}, {"x", cx}, {"y", cy}, {"b", 0}});
  const long long firstSeq = c.seq();
  std::thread reader([&] {
    (void)c.readUntil([&](const Received& r) { return r.seq >= firstSeq + a.events && r.kind == "moving"; },
                      120);
  });
  const auto dragStart = Clock::now();
  const double dragCpu0 = processCpuSeconds();
  // The writer shares the stream with the reader only through Beast's one-read-one-write rule.
  for (int i = 1; i <= a.events; ++i) {
    const double angle = 2 * M_PI * i / a.events;
    c.send(
        {{"t", "move"}, {"x", cx + 200 * std::sin(angle) + 2.0 * i}, {"y", cy + 60 * std::sin(2 * angle)}});
    std::this_thread::sleep_until(dragStart +
                                  std::chrono::milliseconds(static_cast<long long>(i) * a.intervalMs));
  }
  reader.join();
  const auto dragEnd = Clock::now();
  const double dragCpu = processCpuSeconds() - dragCpu0;
  c.send({{"t", "up"}, {"x", cx}, {"y", cy}, {"b", 0}});
  if (auto st = c.readUntil([](const Received& r) { return r.kind == "sharp"; }, 60); !st) return st;

  std::vector<double> latency, renderMs, encodeMs;
  std::size_t moving = 0;
  for (std::size_t i = before; i < c.frames().size(); ++i) {
    const Received& r = c.frames()[i];
    if (r.kind == "moving" && r.at <= dragEnd) {
      ++moving;
      renderMs.push_back(r.renderMs);
      encodeMs.push_back(r.encodeMs);
    }
  }
  double sharpEncode = NAN;
  for (const auto& r : c.frames()) {
    if (r.kind == "sharp") sharpEncode = r.encodeMs;
  }
  for (long long s = firstSeq + 1; s <= firstSeq + a.events; ++s) {
    const auto sent = c.sentAt().at(s);
    for (std::size_t i = before; i < c.frames().size(); ++i) {
      if (c.frames()[i].seq >= s) {
        latency.push_back(std::chrono::duration<double, std::milli>(c.frames()[i].at - sent).count());
        break;
      }
    }
  }
  const double dragS = std::chrono::duration<double>(dragEnd - dragStart).count();
  std::printf("drag:             %d moves every %d ms, %.2f s, %zu frames\n", a.events, a.intervalMs, dragS,
              moving);
  std::printf("frames/s:         %.1f (target >= 20)\n", moving / dragS);
  std::printf(
      "latency ms:       p50 %.1f, p95 %.1f, max %.1f (event -> first frame reflecting it; targets 60, "
      "150)\n",
      percentile(latency, 0.5), percentile(latency, 0.95), percentile(latency, 1.0));
  std::printf("render ms:        p50 %.1f, p95 %.1f (wall, GL thread)\n", percentile(renderMs, 0.5),
              percentile(renderMs, 0.95));
  std::printf("CPU per frame:    %.1f ms (the whole process, all llvmpipe threads, over the drag)\n",
              moving > 0 ? 1e3 * dragCpu / static_cast<double>(moving) : NAN);
  std::printf("encode ms:        JPEG p50 %.1f, p95 %.1f; settled PNG %.1f\n", percentile(encodeMs, 0.5),
              percentile(encodeMs, 0.95), sharpEncode);

  // Idle: nothing is sent; the whole process (server, GL thread, llvmpipe, this client) should sleep.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const double cpu0 = processCpuSeconds();
  const auto i0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(a.idleSeconds));
  const double idleCpu = processCpuSeconds() - cpu0;
  const double idleWall = std::chrono::duration<double>(Clock::now() - i0).count();
  std::printf("idle CPU:         %.3f%% of a core over %.1f s (target < 1%%)\n", 100.0 * idleCpu / idleWall,
              idleWall);
  beast::error_code ec;
  c.stream().close(websocket::close_code::normal, ec);
  return {};
}

}  // namespace

void addBenchExploreCommand(CLI::App& bench, int& exitCode) {
  auto a = std::make_shared<BenchExploreArgs>();
  auto* cmd = bench.add_subcommand(
      "explore",
      "Drive an explorer tab over loopback with an orbit drag: fps, latency, encode time, idle CPU");
  cmd->add_option("results", a->db, "results database (read-only)");
  cmd->add_option("--map", a->map, "map (.bt / .ot), alone or replacing the database's");
  addGlOption(cmd, a->gl);
  cmd->add_option("--width", a->width, "frame width")->capture_default_str()->check(CLI::Range(16, 4096));
  cmd->add_option("--height", a->height, "frame height")->capture_default_str()->check(CLI::Range(16, 4096));
  cmd->add_option("--events", a->events, "mouse moves of the drag")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--interval", a->intervalMs, "ms between moves")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--idle", a->idleSeconds, "seconds of idle CPU measured")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 60.0));
  cmd->callback([a, &exitCode] {
    if (auto st = runBenchExplore(*a); !st) {
      printError("bench explore: " + st.error().describe());
      exitCode = kExitFailure;
      return;
    }
    exitCode = kExitOk;
  });
}

}  // namespace voxbench::app
