// The GL thread: tabs' events -> widgets, camera and ImGui input -> frames -> JPEG.
#include "frame_loop.hpp"

#include <imgui.h>
#include <octomap/OcTree.h>
#include <stb_image_write.h>
#include <turbojpeg.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <ctime>
#include <deque>
#include <fstream>
#include <future>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>
#include <tuple>
#include <utility>

#include "voxbench/explore/panels.hpp"
#include "voxbench/explore/scene_export.hpp"
#include "voxbench/render/renderer.hpp"

namespace voxbench::explore::detail {
namespace {

using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

double msBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// One ImGui input step: the io state of one ImGui frame (ImGui 1.86 reads state, not events,
// so a click's press and release must fall in different frames).
struct InputStep {
  float x = -FLT_MAX, y = -FLT_MAX;
  bool buttons[3] = {false, false, false};  // ImGui order: left, right, middle
  float wheel = 0.0f;
  int key = -1;  // index into io.KeysDown, with keyDown
  bool keyDown = false;
  bool shift = false, ctrl = false, alt = false;
  std::string text;
};

// Our own key indices for io.KeyMap.
const std::map<std::string, ImGuiKey_> kKeys = {{"Tab", ImGuiKey_Tab},
                                                {"ArrowLeft", ImGuiKey_LeftArrow},
                                                {"ArrowRight", ImGuiKey_RightArrow},
                                                {"ArrowUp", ImGuiKey_UpArrow},
                                                {"ArrowDown", ImGuiKey_DownArrow},
                                                {"PageUp", ImGuiKey_PageUp},
                                                {"PageDown", ImGuiKey_PageDown},
                                                {"Home", ImGuiKey_Home},
                                                {"End", ImGuiKey_End},
                                                {"Delete", ImGuiKey_Delete},
                                                {"Backspace", ImGuiKey_Backspace},
                                                {"Enter", ImGuiKey_Enter},
                                                {"Escape", ImGuiKey_Escape},
                                                {"a", ImGuiKey_A},
                                                {"c", ImGuiKey_C},
                                                {"v", ImGuiKey_V},
                                                {"x", ImGuiKey_X},
                                                {"z", ImGuiKey_Z}};

std::string widgetJsonType(ui::WidgetType t) {
  return ui::widgetTypeName(t);
}

json widgetValue(const ui::Widget& w) {
  switch (w.type) {
    case ui::WidgetType::kBool:
      return w.boolValue;
    case ui::WidgetType::kInt:
      return w.intValue;
    case ui::WidgetType::kFloat:
      return w.floatValue;
    case ui::WidgetType::kEnum:
      return w.choices[w.enumIndex];
  }
  return nullptr;
}

// The widgets' values as one comparable string (to notice edits made through the panels).
std::string valuesKey(const ui::WidgetRegistry& widgets) {
  std::string key;
  for (const auto& w : widgets.widgets()) key += widgetValue(w).dump() + ";";
  return key;
}

double pointSegmentDistance(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

class JpegEncoder {
 public:
  JpegEncoder() : handle_(tjInitCompress()) {}
  ~JpegEncoder() {
    if (handle_) tjDestroy(handle_);
  }
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;

  // Appends the JPEG of `img` to `out`.
  core::Status encode(const render::Image& img, int quality, std::string& out) {
    if (!handle_) return core::Error{"libturbojpeg could not start"};
    unsigned char* buf = nullptr;
    unsigned long size = 0;
    const int rc = tjCompress2(handle_, img.pixels.data(), img.width, 0, img.height, TJPF_RGBA, &buf, &size,
                               TJSAMP_420, quality, TJFLAG_FASTDCT);
    if (rc != 0) {
      if (buf) tjFree(buf);
      return core::Error{std::string("JPEG encoding failed: ") + tjGetErrorStr2(handle_)};
    }
    out.append(reinterpret_cast<const char*>(buf), size);
    tjFree(buf);
    return {};
  }

 private:
  tjhandle handle_;
};

// Appends the PNG of `img` to `out` (the settled frame: lossless, so it is the rendered picture).
core::Status encodePng(const render::Image& img, std::string& out) {
  auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                               static_cast<std::size_t>(size));
  };
  // No row filter: the heuristic tries all five on every row, which doubles the time and,
  // on flat-shaded frames, gives larger files (render::writePng makes the same choice).
  stbi_write_png_compression_level = 1;
  stbi_write_force_png_filter = 0;
  if (!stbi_write_png_to_func(append, &out, img.width, img.height, 4, img.pixels.data(), img.width * 4)) {
    return core::Error{"PNG encoding failed"};
  }
  return {};
}

// A drawn path projected into a frame: pixels per state (none for a state behind the camera).
struct ScreenPath {
  std::string planner;
  std::vector<std::optional<glm::dvec2>> points;
};

// The segments of drawn paths binned by the cells of a frame they pass through, to find the
// segments near a point without visiting every segment of every path.
class SegmentGrid {
 public:
  static constexpr double kCell = 16.0;  // pixels

  SegmentGrid(const std::vector<ScreenPath>& paths, int width, int height, double reach)
      : cols_(std::max(1, static_cast<int>(std::ceil(width / kCell)))),
        rows_(std::max(1, static_cast<int>(std::ceil(height / kCell)))),
        cells_(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_)) {
    // A segment within `reach` of a point in the frame has its part near the point inside
    // the frame grown by `reach` (plus a margin): clip to it, then bin the clipped part in
    // pieces of at most a cell, each under every cell its bounding box touches.
    const double m = reach + 2.0;
    const glm::dvec2 lo(-m, -m), hi(width + m, height + m);
    for (std::size_t p = 0; p < paths.size(); ++p) {
      const auto& pts = paths[p].points;
      for (std::size_t i = 1; i < pts.size(); ++i) {
        if (!pts[i - 1] || !pts[i]) continue;
        glm::dvec2 a = *pts[i - 1], b = *pts[i];
        if (!clip(a, b, lo, hi)) continue;
        const int pieces = std::max(1, static_cast<int>(std::ceil(glm::length(b - a) / kCell)));
        for (int k = 0; k < pieces; ++k) {
          const glm::dvec2 u = glm::mix(a, b, double(k) / pieces), v = glm::mix(a, b, double(k + 1) / pieces);
          forCells(glm::min(u, v), glm::max(u, v), [&](std::vector<Entry>& cell) {
            const Entry e{static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(i)};
            if (cell.empty() || !(cell.back().path == e.path && cell.back().segment == e.segment))
              cell.push_back(e);
          });
        }
      }
    }
  }

  // Calls f(path, segment) (segment i joins points i - 1 and i) for each binned segment that
  // may pass within `reach` of p (a superset; a segment may come more than once).
  template <typename F>
  void near(glm::dvec2 p, double reach, F&& f) {
    forCells(p - (reach + 1.0), p + (reach + 1.0), [&](std::vector<Entry>& cell) {
      for (const Entry& e : cell) f(e.path, e.segment);
    });
  }

 private:
  struct Entry {
    std::uint32_t path, segment;
  };

  // Liang-Barsky: clips segment ab to the box [lo, hi]; false when nothing is left.
  static bool clip(glm::dvec2& a, glm::dvec2& b, glm::dvec2 lo, glm::dvec2 hi) {
    double t0 = 0.0, t1 = 1.0;
    const glm::dvec2 d = b - a;
    for (int axis = 0; axis < 2; ++axis) {
      for (const auto& [q, r] :
           {std::pair{-d[axis], a[axis] - lo[axis]}, std::pair{d[axis], hi[axis] - a[axis]}}) {
        if (q == 0.0) {
          if (r < 0.0) return false;
          continue;
        }
        const double t = r / q;
        if (q < 0.0) {
          if (t > t1) return false;
          t0 = std::max(t0, t);
        } else {
          if (t < t0) return false;
          t1 = std::min(t1, t);
        }
      }
    }
    const glm::dvec2 start = a + t0 * d;
    b = a + t1 * d;
    a = start;
    return true;
  }

  template <typename F>
  void forCells(glm::dvec2 lo, glm::dvec2 hi, F&& f) {
    auto index = [](double v, int n) {
      return std::clamp(static_cast<int>(std::floor(v / kCell)), 0, n - 1);
    };
    for (int y = index(lo.y, rows_), y1 = index(hi.y, rows_); y <= y1; ++y) {
      for (int x = index(lo.x, cols_), x1 = index(hi.x, cols_); x <= x1; ++x) {
        f(cells_[static_cast<std::size_t>(y) * static_cast<std::size_t>(cols_) +
                 static_cast<std::size_t>(x)]);
      }
    }
  }

  int cols_, rows_;
  std::vector<std::vector<Entry>> cells_;
};

}  // namespace

// A tab's messages waiting for the GL thread (guarded by State::mutex).
struct Inbox {
  std::deque<ClientEvent> events;
  Deliver deliver;
  bool raw = false;
  bool closed = false;
};

// A tab's state on the GL thread.
struct Tab {
  int id = 0;
  Deliver deliver;
  bool raw = false;  // frames as images (the window), not JPEG / PNG
  std::unique_ptr<render::Renderer> renderer;
  std::unique_ptr<ui::Explorer> explorer;
  int width = 1280, height = 720;
  bool sized = false;
  enum class Drag { kNone, kOrbit, kPan, kUi } drag = Drag::kNone;
  double lastX = 0, lastY = 0, downX = 0, downY = 0;
  bool wantsMouse = false, wantsKeyboard = false;
  std::deque<InputStep> steps;  // ImGui input, one step per ImGui frame
  InputStep io;                 // the current ImGui input state
  long long seq = 0;
  bool needsRender = true;
  bool playing = false;
  Clock::time_point lastTick{};
  std::optional<Clock::time_point> sharpDue;
  render::Image last;
  std::string status;  // last error shown in the status line
  int frames = 0, saves = 0;
  double renderMs = 0;
};

struct FrameLoop::State {
  ServerOptions options;
  Dataset dataset;
  const octomap::OcTree* tree = nullptr;
  std::unique_ptr<render::GlContext> context;
  std::string glDescription;

  std::mutex mutex;
  std::condition_variable wake;
  bool stopping = false;
  bool pending = false;
  int nextId = 1;
  std::map<int, Inbox> inboxes;

  std::thread thread;
  // GL thread only:
  std::map<int, Tab> tabs;
  JpegEncoder encoder;

  void run();
  void openOnGl(int id, Deliver deliver, bool raw);
  void deliverFrame(Tab& tab, json header, const char* format, std::string encoded);
  void apply(Tab& tab, const ClientEvent& e);
  void orbit(Tab& tab, double dx, double dy);
  void pan(Tab& tab, double dx, double dy);
  void zoom(Tab& tab, double steps);
  [[nodiscard]] std::vector<ScreenPath> screenPaths(const Tab& tab) const;
  void pick(Tab& tab, double x, double y);
  void save(Tab& tab);
  void renderFrame(Tab& tab);
  void sendSharp(Tab& tab);
  void sendText(Tab& tab, const json& j);
  json header(const Tab& tab, const char* kind, double encodeMs) const;
};

core::Result<std::unique_ptr<FrameLoop>> FrameLoop::start(const ServerOptions& options, Dataset dataset,
                                                          const octomap::OcTree& tree) {
  auto state = std::make_unique<State>();
  state->options = options;
  state->dataset = std::move(dataset);
  state->tree = &tree;
  std::promise<core::Status> ready;
  auto started = ready.get_future();
  State* s = state.get();
  state->thread = std::thread([s, &ready] {
    auto ctx = render::createContext(render::ContextOptions{s->options.gl, 0, 0});
    if (!ctx) {
      ready.set_value(ctx.error());
      return;
    }
    s->context = std::move(ctx.value());
    const auto& info = s->context->info();
    s->glDescription = info.platform + ": " + info.renderer + " (" + info.version + ")";
    ready.set_value(core::Status{});
    s->run();
  });
  if (auto st = started.get(); !st) {
    state->thread.join();
    return st.error();
  }
  return std::unique_ptr<FrameLoop>(new FrameLoop(std::move(state)));
}

FrameLoop::FrameLoop(std::unique_ptr<State> state) : state_(std::move(state)) {}

FrameLoop::~FrameLoop() {
  stop();
  if (state_->thread.joinable()) state_->thread.join();
}

std::string FrameLoop::glDescription() const {
  return state_->glDescription;
}

int FrameLoop::openTab(Deliver deliver, bool raw) {
  std::lock_guard lock(state_->mutex);
  const int id = state_->nextId++;
  state_->inboxes[id].deliver = std::move(deliver);
  state_->inboxes[id].raw = raw;
  state_->pending = true;
  state_->wake.notify_one();
  return id;
}

void FrameLoop::push(int tab, const ClientEvent& event) {
  std::lock_guard lock(state_->mutex);
  auto it = state_->inboxes.find(tab);
  if (it == state_->inboxes.end() || it->second.closed) return;
  auto& q = it->second.events;
  using K = ClientEvent::Kind;
  if (!q.empty() && event.kind == K::kMove && q.back().kind == K::kMove) {
    q.back() = event;  // the newest position wins
  } else if (!q.empty() && event.kind == K::kWheel && q.back().kind == K::kWheel) {
    const double dy = q.back().wheelY + event.wheelY;
    q.back() = event;
    q.back().wheelY = dy;
  } else {
    q.push_back(event);
  }
  state_->pending = true;
  state_->wake.notify_one();
}

void FrameLoop::closeTab(int tab) {
  std::lock_guard lock(state_->mutex);
  auto it = state_->inboxes.find(tab);
  if (it == state_->inboxes.end()) return;
  it->second.closed = true;
  state_->pending = true;
  state_->wake.notify_one();
}

void FrameLoop::stop() {
  std::lock_guard lock(state_->mutex);
  state_->stopping = true;
  state_->wake.notify_one();
}

void FrameLoop::State::run() {
  for (;;) {
    std::vector<std::tuple<int, Deliver, bool>> opened;
    std::vector<int> closed;
    std::map<int, std::deque<ClientEvent>> events;
    {
      std::unique_lock lock(mutex);
      // Sleep until an event arrives or the next sharp frame / replay step is due.
      std::optional<Clock::time_point> due;
      for (auto& [id, tab] : tabs) {
        if (tab.sharpDue) due = due ? std::min(*due, *tab.sharpDue) : *tab.sharpDue;
        if (tab.playing) {
          const auto next = tab.lastTick + std::chrono::milliseconds(33);
          due = due ? std::min(*due, next) : next;
        }
        if (tab.needsRender) due = Clock::now();
      }
      auto ready = [&] { return stopping || pending; };
      if (due) {
        wake.wait_until(lock, *due, ready);
      } else {
        wake.wait(lock, ready);
      }
      if (stopping) break;
      pending = false;
      for (auto it = inboxes.begin(); it != inboxes.end();) {
        if (it->second.closed) {
          closed.push_back(it->first);
          it = inboxes.erase(it);
          continue;
        }
        if (!tabs.count(it->first)) opened.emplace_back(it->first, it->second.deliver, it->second.raw);
        if (!it->second.events.empty()) events[it->first] = std::move(it->second.events);
        it->second.events.clear();
        ++it;
      }
    }
    for (int id : closed) tabs.erase(id);  // frees its renderer, explorer and ImGui context
    for (auto& [id, deliver, raw] : opened) openOnGl(id, std::move(deliver), raw);
    for (auto& [id, list] : events) {
      auto it = tabs.find(id);
      if (it == tabs.end()) continue;
      for (const ClientEvent& e : list) apply(it->second, e);
    }
    const auto now = Clock::now();
    for (auto& [id, tab] : tabs) {
      if (tab.playing && now >= tab.lastTick + std::chrono::milliseconds(33)) {
        const double dt = std::min(0.2, std::chrono::duration<double>(now - tab.lastTick).count());
        tab.lastTick = now;
        ui::WidgetRegistry& w = tab.explorer->widgets();
        const double t = std::min(1.0, w.getFloat("Replay/Time") + dt / 10.0);
        (void)w.set("Replay/Time", t);
        if (t >= 1.0) tab.playing = false;
        tab.needsRender = true;
      }
      if (tab.needsRender && tab.sized) {
        renderFrame(tab);
      } else if (tab.sharpDue && now >= *tab.sharpDue) {
        sendSharp(tab);
      }
    }
  }
  tabs.clear();
  context.reset();
}

void FrameLoop::State::openOnGl(int id, Deliver deliver, bool raw) {
  Tab& tab = tabs[id];
  tab.id = id;
  tab.deliver = std::move(deliver);
  tab.raw = raw;
  auto fail = [&](const core::Error& e) {
    sendText(tab, {{"t", "error"}, {"fatal", true}, {"message", e.describe()}});
    tabs.erase(id);
  };
  auto renderer = render::Renderer::create(*context);
  if (!renderer) return fail(renderer.error());
  tab.renderer = std::move(renderer.value());
  auto explorer = ui::Explorer::create(*tab.renderer, *tree, dataset.trials);
  if (!explorer) return fail(explorer.error());
  tab.explorer = std::move(explorer.value());
  (void)tab.explorer->widgets().set("Layers/UI", true);
  (void)tab.explorer->widgets().set("View/CutZ", tab.explorer->suggestedCutZ());
  Tab* t = &tab;
  tab.explorer->overlay().setInputHook([t] {
    ImGuiIO& io = ImGui::GetIO();
    if (io.KeyMap[ImGuiKey_Tab] != ImGuiKey_Tab) {
      for (int k = 0; k < ImGuiKey_COUNT; ++k) io.KeyMap[k] = k;
    }
    if (!t->steps.empty()) {
      t->io = t->steps.front();
      t->steps.pop_front();
    } else {
      t->io.wheel = 0.0f;
      t->io.text.clear();
      t->io.key = -1;
    }
    io.MousePos = ImVec2(t->io.x, t->io.y);
    for (int b = 0; b < 3; ++b) io.MouseDown[b] = t->io.buttons[b];
    io.MouseWheel = t->io.wheel;
    io.KeyShift = t->io.shift;
    io.KeyCtrl = t->io.ctrl;
    io.KeyAlt = t->io.alt;
    if (t->io.key >= 0) io.KeysDown[t->io.key] = t->io.keyDown;
    if (!t->io.text.empty()) io.AddInputCharactersUTF8(t->io.text.c_str());
    // A key's press is seen by this frame; later frames keep it down until its release.
    t->io.text.clear();
    t->io.wheel = 0.0f;
  });
  addAnalysisWidgets(tab.explorer->widgets(), dataset.trials.planners);
  if (!dataset.metrics.empty()) (void)tab.explorer->widgets().set("Layers/Metrics", true);
  if (!dataset.charts.empty()) (void)tab.explorer->widgets().set("Layers/Charts", std::string("status"));
  tab.explorer->setPanelHook([this, t](ui::Overlay& o, int w, int h) {
    drawAnalysisPanels(o, t->explorer->widgets(), dataset, w, h);
  });
  json list = json::array();
  for (const ui::Widget& w : tab.explorer->widgets().widgets()) {
    json j = {
        {"path", w.path}, {"type", widgetJsonType(w.type)}, {"value", widgetValue(w)}, {"hidden", w.hidden}};
    if (w.type == ui::WidgetType::kInt || w.type == ui::WidgetType::kFloat) {
      j["min"] = w.min;
      j["max"] = w.max;
    }
    if (w.type == ui::WidgetType::kEnum) j["choices"] = w.choices;
    if (w.swatch.a > 0) {
      char c[8];
      std::snprintf(c, sizeof c, "#%02x%02x%02x", static_cast<int>(w.swatch.r * 255),
                    static_cast<int>(w.swatch.g * 255), static_cast<int>(w.swatch.b * 255));
      j["color"] = c;
    }
    list.push_back(std::move(j));
  }
  sendText(tab, {{"t", "widgets"},
                 {"widgets", std::move(list)},
                 {"title", dataset.trials.title},
                 {"gl", glDescription}});
}

void FrameLoop::State::sendText(Tab& tab, const json& j) {
  if (tab.deliver) tab.deliver({false, std::make_shared<const std::string>(j.dump()), nullptr});
}

void FrameLoop::State::orbit(Tab& tab, double dx, double dy) {
  ui::WidgetRegistry& w = tab.explorer->widgets();
  if (w.getEnum("View/Camera/Mode") == "top") return pan(tab, dx, dy);
  double yaw = w.getFloat("View/Camera/Yaw") - 0.4 * dx;
  yaw = std::remainder(yaw, 360.0);
  const ui::Widget* pitchWidget = w.find("View/Camera/Pitch");
  const double pitch =
      std::clamp(w.getFloat("View/Camera/Pitch") + 0.3 * dy, pitchWidget->min, pitchWidget->max);
  (void)w.set("View/Camera/Yaw", std::clamp(yaw, -180.0, 180.0));
  (void)w.set("View/Camera/Pitch", pitch);
}

void FrameLoop::State::pan(Tab& tab, double dx, double dy) {
  ui::WidgetRegistry& w = tab.explorer->widgets();
  const render::Camera& cam = tab.explorer->lastCamera();
  const glm::dvec3 forward = glm::normalize(cam.target - cam.eye);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, cam.up));
  const glm::dvec3 up = glm::cross(right, forward);
  const double metresPerPixel =
      cam.projection == render::Projection::kPerspective
          ? 2.0 * glm::length(cam.target - cam.eye) * std::tan(glm::radians(cam.fovYDeg) / 2) / tab.height
          : cam.orthoHeight / tab.height;
  const glm::dvec3 move = (-dx * right + dy * up) * metresPerPixel;
  (void)w.set("View/Camera/PanX", w.getFloat("View/Camera/PanX") + move.x);
  (void)w.set("View/Camera/PanY", w.getFloat("View/Camera/PanY") + move.y);
  if (w.getEnum("View/Camera/Mode") != "top") {
    (void)w.set("View/Camera/PanZ", w.getFloat("View/Camera/PanZ") + move.z);
  }
}

void FrameLoop::State::zoom(Tab& tab, double steps) {
  ui::WidgetRegistry& w = tab.explorer->widgets();
  const render::Camera& cam = tab.explorer->lastCamera();
  double d = w.getFloat("View/Camera/Distance");
  if (d <= 0) {
    d = cam.projection == render::Projection::kPerspective ? glm::length(cam.target - cam.eye)
                                                           : cam.orthoHeight;
  }
  d = std::clamp(d * std::pow(1.15, steps), 0.5, 10000.0);
  (void)w.set("View/Camera/Distance", d);
}

std::vector<ScreenPath> FrameLoop::State::screenPaths(const Tab& tab) const {
  std::vector<ScreenPath> out;
  auto runs = tab.explorer->selectedRuns();
  if (!runs || !tab.explorer->widgets().getBool("Layers/Paths")) return out;
  const render::Camera& cam = tab.explorer->lastCamera();
  const glm::dmat4 vp =
      glm::dmat4(cam.projectionMatrix(double(tab.width) / tab.height)) * glm::dmat4(cam.viewMatrix());
  for (const ui::TrialRun* r : *runs) {
    ScreenPath sp{r->planner, {}};
    for (const core::Pose& p : r->path) {
      const glm::dvec4 c = vp * glm::dvec4(p.x, p.y, p.z, 1.0);
      if (c.w <= 1e-9) {
        sp.points.push_back(std::nullopt);  // behind the camera
        continue;
      }
      sp.points.emplace_back(
          glm::dvec2((c.x / c.w * 0.5 + 0.5) * tab.width, (0.5 - c.y / c.w * 0.5) * tab.height));
    }
    out.push_back(std::move(sp));
  }
  return out;
}

void FrameLoop::State::pick(Tab& tab, double x, double y) {
  double best = 10.0;  // pixels
  std::string chosen;
  for (const ScreenPath& sp : screenPaths(tab)) {
    for (std::size_t i = 1; i < sp.points.size(); ++i) {
      if (!sp.points[i - 1] || !sp.points[i]) continue;
      const double d = pointSegmentDistance({x, y}, *sp.points[i - 1], *sp.points[i]);
      if (d < best) best = d, chosen = sp.planner;
    }
  }
  (void)tab.explorer->widgets().set("Trial/Selected", chosen.empty() ? std::string("none") : chosen);
}

void FrameLoop::State::save(Tab& tab) {
  SceneSource source{dataset.mapPath, dataset.resultsPath, dataset.trials.title};
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  const std::string base =
      std::string("explore-") + stamp + "-tab" + std::to_string(tab.id) + "-" + std::to_string(++tab.saves);
  const std::string text =
      sceneScriptText(tab.explorer->widgets(), source, tab.width, tab.height, base + ".png");
  json reply = {{"t", "scene"}, {"name", base + ".yaml"}, {"text", text}, {"seq", tab.seq}};
  if (!options.scenesDir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(options.scenesDir, ec);
    const auto path = options.scenesDir / (base + ".yaml");
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    if (ec || !out) {
      reply["error"] = "cannot write " + path.string();
    } else {
      reply["path"] = path.string();
    }
  }
  sendText(tab, reply);
}

void FrameLoop::State::apply(Tab& tab, const ClientEvent& e) {
  using K = ClientEvent::Kind;
  tab.seq = std::max(tab.seq, e.seq);
  ui::WidgetRegistry& w = tab.explorer->widgets();
  // ImGui's buttons: 0 left, 1 right, 2 middle; the browser's: 0 left, 1 middle, 2 right.
  const int imguiButton = e.button == 1 ? 2 : (e.button == 2 ? 1 : 0);
  auto step = [&]() -> InputStep& {
    InputStep s = tab.steps.empty() ? tab.io : tab.steps.back();
    s.wheel = 0;
    s.text.clear();
    s.key = -1;
    tab.steps.push_back(s);
    return tab.steps.back();
  };
  switch (e.kind) {
    case K::kSize:
      tab.width = e.width;
      tab.height = e.height;
      tab.sized = true;
      break;
    case K::kDown: {
      InputStep& s = step();
      s.x = static_cast<float>(e.x), s.y = static_cast<float>(e.y);
      s.buttons[imguiButton] = true;
      s.shift = e.shift, s.ctrl = e.ctrl, s.alt = e.alt;  // Ctrl+click turns a slider into a text field
      tab.downX = tab.lastX = e.x;
      tab.downY = tab.lastY = e.y;
      if (tab.wantsMouse) {
        tab.drag = Tab::Drag::kUi;
      } else {
        tab.drag = (e.button == 2 || e.button == 1 || e.shift) ? Tab::Drag::kPan : Tab::Drag::kOrbit;
      }
      break;
    }
    case K::kMove: {
      if (!tab.steps.empty() && tab.steps.back().key < 0 && tab.steps.back().text.empty()) {
        tab.steps.back().x = static_cast<float>(e.x), tab.steps.back().y = static_cast<float>(e.y);
      } else {
        InputStep& s = step();
        s.x = static_cast<float>(e.x), s.y = static_cast<float>(e.y);
      }
      if (tab.drag == Tab::Drag::kOrbit) orbit(tab, e.x - tab.lastX, e.y - tab.lastY);
      if (tab.drag == Tab::Drag::kPan) pan(tab, e.x - tab.lastX, e.y - tab.lastY);
      tab.lastX = e.x;
      tab.lastY = e.y;
      break;
    }
    case K::kUp: {
      InputStep& s = step();
      s.x = static_cast<float>(e.x), s.y = static_cast<float>(e.y);
      s.buttons[imguiButton] = false;
      const bool click = std::abs(e.x - tab.downX) + std::abs(e.y - tab.downY) < 4;
      if (tab.drag == Tab::Drag::kOrbit && click) pick(tab, e.x, e.y);
      tab.drag = Tab::Drag::kNone;
      break;
    }
    case K::kWheel:
      if (tab.wantsMouse) {
        step().wheel = static_cast<float>(-e.wheelY / 100.0);
      } else {
        zoom(tab, std::clamp(e.wheelY / 100.0, -20.0, 20.0));
      }
      break;
    case K::kDoubleClick:
      if (!tab.wantsMouse) {
        (void)w.set("View/Camera/Mode", std::string("orbit"));
        (void)w.set("View/Camera/Distance", 0.0);
        for (const char* p : {"View/Camera/PanX", "View/Camera/PanY", "View/Camera/PanZ"})
          (void)w.set(p, 0.0);
      }
      break;
    case K::kKey: {
      const InputStep& now = tab.steps.empty() ? tab.io : tab.steps.back();
      const bool modifiers = now.shift != e.shift || now.ctrl != e.ctrl || now.alt != e.alt;
      if (tab.wantsKeyboard || !tab.steps.empty() || modifiers) {
        auto k =
            kKeys.find(e.key.size() == 1 ? std::string(1, static_cast<char>(std::tolower(e.key[0]))) : e.key);
        InputStep& s = step();
        s.shift = e.shift, s.ctrl = e.ctrl, s.alt = e.alt;
        if (k != kKeys.end()) {
          s.key = k->second;
          s.keyDown = e.down;
        }
      }
      if (!tab.wantsKeyboard && e.down) {
        if (e.key == "ArrowLeft") orbit(tab, -12, 0);
        if (e.key == "ArrowRight") orbit(tab, 12, 0);
        if (e.key == "ArrowUp") orbit(tab, 0, 12);
        if (e.key == "ArrowDown") orbit(tab, 0, -12);
        if (e.key == "+" || e.key == "=") zoom(tab, -1);
        if (e.key == "-") zoom(tab, 1);
        if (e.key == " ") tab.playing = !tab.playing, tab.lastTick = Clock::now();
      }
      break;
    }
    case K::kText:
      // Queued input (a click that opens a text field) may still make ImGui want the text.
      if (tab.wantsKeyboard || !tab.steps.empty()) step().text = e.key;
      break;
    case K::kSet:
      if (auto st = w.set(e.path, e.value); !st) {
        sendText(tab, {{"t", "error"}, {"message", e.path + ": " + st.error().message}, {"seq", e.seq}});
      }
      break;
    case K::kPlay:
      tab.playing = e.down;
      tab.lastTick = Clock::now();
      if (tab.playing) {
        (void)w.set("Replay/Robot", true);
        if (w.getFloat("Replay/Time") >= 1.0) (void)w.set("Replay/Time", 0.0);
      }
      break;
    case K::kSave:
      save(tab);
      return;
  }
  tab.needsRender = true;
}

json FrameLoop::State::header(const Tab& tab, const char* kind, double encodeMs) const {
  const ui::WidgetRegistry& w = tab.explorer->widgets();
  json values = json::object();
  for (const ui::Widget& widget : w.widgets()) values[widget.path] = widgetValue(widget);
  // The point of each drawn path nearest the frame's centre where a click picks it.
  json paths = json::object();
  const glm::dvec2 centre(tab.width / 2.0, tab.height / 2.0);
  const std::vector<ScreenPath> drawn = screenPaths(tab);
  constexpr double kApart = 6.0;  // pixels from every other planner's path
  SegmentGrid grid(drawn, tab.width, tab.height, kApart);
  for (const ScreenPath& sp : drawn) {
    std::optional<glm::dvec2> best;
    for (std::size_t i = 1; i < sp.points.size(); ++i) {
      if (!sp.points[i - 1] || !sp.points[i]) continue;
      for (double f : {0.0, 0.25, 0.5, 0.75}) {
        const glm::dvec2 p = glm::mix(*sp.points[i - 1], *sp.points[i], f);
        if (p.x < 0 || p.y < 0 || p.x >= tab.width || p.y >= tab.height) continue;
        if (best && glm::length(p - centre) >= glm::length(*best - centre)) continue;
        // Only where a click picks this path: away from every other drawn path.
        bool alone = true;
        grid.near(p, kApart, [&](std::size_t o, std::size_t s) {
          const ScreenPath& other = drawn[o];
          if (alone && &other != &sp && other.planner != sp.planner &&
              pointSegmentDistance(p, *other.points[s - 1], *other.points[s]) < kApart)
            alone = false;
        });
        if (alone) best = p;
      }
    }
    if (best) paths[sp.planner] = {std::round(best->x), std::round(best->y)};
  }
  const render::Camera& c = tab.explorer->lastCamera();
  return {{"seq", tab.seq},
          {"kind", kind},
          {"frame", tab.frames},
          {"w", tab.last.width},
          {"h", tab.last.height},
          {"renderMs", tab.renderMs},
          {"encodeMs", encodeMs},
          {"eye", {c.eye.x, c.eye.y, c.eye.z}},
          {"target", {c.target.x, c.target.y, c.target.z}},
          {"values", std::move(values)},
          {"playing", tab.playing},
          {"selected", w.getEnum("Trial/Selected")},
          {"status", tab.status},
          {"paths", std::move(paths)}};
}

namespace {

std::shared_ptr<const std::string> packFrame(const json& header, const std::string& jpeg) {
  const std::string h = header.dump();
  auto out = std::make_shared<std::string>();
  out->reserve(4 + h.size() + jpeg.size());
  const auto n = static_cast<std::uint32_t>(h.size());
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((n >> (8 * i)) & 0xff));
  out->append(h);
  out->append(jpeg);
  return out;
}

}  // namespace

void FrameLoop::State::renderFrame(Tab& tab) {
  tab.needsRender = false;
  const std::string before = valuesKey(tab.explorer->widgets());
  const auto t0 = Clock::now();
  tab.explorer->setSamples(1);  // moving frames: no multisampling (the settled one has it)
  tab.explorer->setKeepOverlay(true);
  auto img = tab.explorer->render(tab.width, tab.height);
  tab.renderMs = msBetween(t0, Clock::now());
  const bool ui = tab.explorer->widgets().getBool("Layers/UI");
  {
    ImGuiIO& io = ImGui::GetIO();  // the explorer's overlay left its context current
    tab.wantsMouse = ui && io.WantCaptureMouse;
    tab.wantsKeyboard = ui && io.WantCaptureKeyboard;
  }
  if (!img) {
    tab.status = img.error().message;
    sendText(tab, {{"t", "error"}, {"message", img.error().message}, {"seq", tab.seq}});
    return;
  }
  tab.status.clear();
  tab.last = std::move(img.value());
  ++tab.frames;
  // A panel edit (made while the overlay drew) or ImGui input still queued needs one more frame.
  // ImGui sizes auto-fitting panels over a few frames: a new tab's first frames settle them.
  if (valuesKey(tab.explorer->widgets()) != before || !tab.steps.empty() || tab.frames < 3)
    tab.needsRender = true;
  tab.sharpDue = Clock::now() + std::chrono::milliseconds(options.settleMs);
  if (tab.raw) return deliverFrame(tab, header(tab, "moving", 0.0), "raw", {});
  const auto e0 = Clock::now();
  std::string jpeg;
  if (auto st = encoder.encode(tab.last, options.movingQuality, jpeg); !st) {
    sendText(tab, {{"t", "error"}, {"message", st.error().message}});
    return;
  }
  deliverFrame(tab, header(tab, "moving", msBetween(e0, Clock::now())), "jpeg", std::move(jpeg));
}

void FrameLoop::State::deliverFrame(Tab& tab, json h, const char* format, std::string encoded) {
  h["format"] = format;
  if (tab.raw) {
    tab.deliver({true, std::make_shared<const std::string>(h.dump()),
                 std::make_shared<const render::Image>(tab.last)});
  } else {
    tab.deliver({true, packFrame(h, encoded), nullptr});
  }
}

void FrameLoop::State::sendSharp(Tab& tab) {
  tab.sharpDue.reset();
  // The settled frame is the picture `voxbench scene` makes of this view: multisampled, lossless.
  const auto t0 = Clock::now();
  tab.explorer->setSamples(4);
  tab.explorer->setKeepOverlay(false);
  auto img = tab.explorer->render(tab.width, tab.height);
  tab.renderMs = msBetween(t0, Clock::now());
  if (!img) return;
  tab.last = std::move(img.value());
  if (tab.raw) return deliverFrame(tab, header(tab, "sharp", 0.0), "raw", {});
  const auto e0 = Clock::now();
  std::string png;
  if (auto st = encodePng(tab.last, png); !st) return;
  deliverFrame(tab, header(tab, "sharp", msBetween(e0, Clock::now())), "png", std::move(png));
}

}  // namespace voxbench::explore::detail
