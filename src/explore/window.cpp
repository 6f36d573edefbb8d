// The explorer in a GLFW window: one more tab of the frame loop, fed by GLFW's events; its
// frames are drawn with glDrawPixels into the window's own (GLX) context on the main thread.
#include "voxbench/explore/window.hpp"

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <nlohmann/json.hpp>

#include "frame_loop.hpp"

#ifdef VOXBENCH_WITH_GLFW
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#endif

namespace voxbench::explore {

#ifndef VOXBENCH_WITH_GLFW

bool windowSupported() noexcept {
  return false;
}

core::Status runWindow(const WindowOptions&, Dataset, const octomap::OcTree&,
                       const std::function<void(const std::string&)>&) {
  return core::Error{"this voxbench was built without GLFW (libglfw3-dev): no --window"};
}

#else

namespace {

using json = nlohmann::json;

// The few GL 1.x entry points the window needs, looked up through GLFW (the window's context is
// GLX, the frame loop's EGL or OSMesa: nothing here links libGL).
struct WindowGl {
  void (*viewport)(int, int, int, int) = nullptr;
  void (*clearColor)(float, float, float, float) = nullptr;
  void (*clear)(unsigned) = nullptr;
  void (*pixelZoom)(float, float) = nullptr;
  void (*windowPos2i)(int, int) = nullptr;
  void (*pixelStorei)(unsigned, int) = nullptr;
  void (*drawPixels)(int, int, unsigned, unsigned, const void*) = nullptr;

  bool load() {
    auto get = [](auto& fn, const char* name) {
      fn = reinterpret_cast<std::remove_reference_t<decltype(fn)> >(glfwGetProcAddress(name));
      return fn != nullptr;
    };
    return get(viewport, "glViewport") && get(clearColor, "glClearColor") && get(clear, "glClear") &&
           get(pixelZoom, "glPixelZoom") && get(windowPos2i, "glWindowPos2i") &&
           get(pixelStorei, "glPixelStorei") && get(drawPixels, "glDrawPixels");
  }
};

constexpr unsigned kGlColorBufferBit = 0x4000, kGlRgba = 0x1908, kGlUnsignedByte = 0x1401,
                   kGlUnpackAlignment = 0x0CF5;

std::atomic<bool> gStopRequested{false};
extern "C" void onStopSignal(int) {
  gStopRequested.store(true);
}

std::string gGlfwError;  // the last GLFW error (main thread)
extern "C" void onGlfwError(int, const char* description) {
  gGlfwError = description ? description : "unknown error";
}

// The browser's KeyboardEvent.key names of the keys the frame loop knows (frame_input.cpp's kKeys).
std::string keyName(int key, int scancode) {
  switch (key) {
    case GLFW_KEY_TAB:
      return "Tab";
    case GLFW_KEY_LEFT:
      return "ArrowLeft";
    case GLFW_KEY_RIGHT:
      return "ArrowRight";
    case GLFW_KEY_UP:
      return "ArrowUp";
    case GLFW_KEY_DOWN:
      return "ArrowDown";
    case GLFW_KEY_PAGE_UP:
      return "PageUp";
    case GLFW_KEY_PAGE_DOWN:
      return "PageDown";
    case GLFW_KEY_HOME:
      return "Home";
    case GLFW_KEY_END:
      return "End";
    case GLFW_KEY_DELETE:
      return "Delete";
    case GLFW_KEY_BACKSPACE:
      return "Backspace";
    case GLFW_KEY_ENTER:
    case GLFW_KEY_KP_ENTER:
      return "Enter";
    case GLFW_KEY_ESCAPE:
      return "Escape";
    case GLFW_KEY_SPACE:
      return " ";
    case GLFW_KEY_KP_ADD:
      return "+";
    case GLFW_KEY_KP_SUBTRACT:
      return "-";
    case GLFW_KEY_LEFT_SHIFT:
    case GLFW_KEY_RIGHT_SHIFT:
      return "Shift";
    case GLFW_KEY_LEFT_CONTROL:
    case GLFW_KEY_RIGHT_CONTROL:
      return "Control";
    case GLFW_KEY_LEFT_ALT:
    case GLFW_KEY_RIGHT_ALT:
      return "Alt";
    default:
      break;
  }
  const char* name = glfwGetKeyName(key, scancode);
  return name ? name : "";
}

void appendUtf8(std::string& out, unsigned cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// The window's side of the tab: GLFW events -> ClientEvents, frames from the GL thread -> pixels.
struct WindowTab {
  detail::FrameLoop* loop = nullptr;
  int tab = 0;
  long long seq = 0;
  double cursorX = 0, cursorY = 0;  // framebuffer pixels
  double lastClickTime = -1, lastClickX = 0, lastClickY = 0;

  std::mutex mutex;  // guards the fields below (written by the GL thread)
  std::shared_ptr<const render::Image> frame;
  std::string frameKind;
  bool fresh = false;
  std::vector<std::string> notes;  // saved scenes and errors, printed by the main thread

  void push(ClientEvent e) {
    e.seq = ++seq;
    loop->push(tab, e);
  }
};

WindowTab* tabOf(GLFWwindow* w) {
  return static_cast<WindowTab*>(glfwGetWindowUserPointer(w));
}

// Window coordinates -> framebuffer pixels (they differ on a scaled display).
void toPixels(GLFWwindow* w, double& x, double& y) {
  int ww = 0, wh = 0, fw = 0, fh = 0;
  glfwGetWindowSize(w, &ww, &wh);
  glfwGetFramebufferSize(w, &fw, &fh);
  if (ww > 0 && wh > 0) {
    x *= double(fw) / ww;
    y *= double(fh) / wh;
  }
}

void installCallbacks(GLFWwindow* window) {
  glfwSetFramebufferSizeCallback(window, [](GLFWwindow* w, int width, int height) {
    if (width <= 0 || height <= 0) return;  // minimised
    ClientEvent e;
    e.kind = ClientEvent::Kind::kSize;
    e.width = std::clamp(width, 16, kMaxFrameSide);
    e.height = std::clamp(height, 16, kMaxFrameSide);
    tabOf(w)->push(e);
  });
  glfwSetCursorPosCallback(window, [](GLFWwindow* w, double x, double y) {
    toPixels(w, x, y);
    WindowTab* t = tabOf(w);
    t->cursorX = x, t->cursorY = y;
    ClientEvent e;
    e.kind = ClientEvent::Kind::kMove;
    e.x = x, e.y = y;
    t->push(e);
  });
  glfwSetCursorEnterCallback(window, [](GLFWwindow* w, int entered) {
    if (entered || glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) return;
    ClientEvent e;  // as the page does: no panel stays highlighted
    e.kind = ClientEvent::Kind::kMove;
    e.x = e.y = -10000;
    tabOf(w)->push(e);
  });
  glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int button, int action, int mods) {
    WindowTab* t = tabOf(w);
    ClientEvent e;
    e.x = t->cursorX, e.y = t->cursorY;
    // The page's buttons: 0 left, 1 middle, 2 right.
    e.button = button == GLFW_MOUSE_BUTTON_RIGHT ? 2 : (button == GLFW_MOUSE_BUTTON_MIDDLE ? 1 : 0);
    if (button > GLFW_MOUSE_BUTTON_MIDDLE) return;
    e.shift = (mods & GLFW_MOD_SHIFT) != 0;
    e.ctrl = (mods & GLFW_MOD_CONTROL) != 0;
    e.alt = (mods & GLFW_MOD_ALT) != 0;
    e.kind = action == GLFW_PRESS ? ClientEvent::Kind::kDown : ClientEvent::Kind::kUp;
    t->push(e);
    if (action == GLFW_RELEASE && e.button == 0) {
      const double now = glfwGetTime();
      const bool near = std::abs(e.x - t->lastClickX) + std::abs(e.y - t->lastClickY) < 6;
      if (t->lastClickTime >= 0 && now - t->lastClickTime < 0.4 && near) {
        ClientEvent d = e;
        d.kind = ClientEvent::Kind::kDoubleClick;
        t->push(d);
        t->lastClickTime = -1;
      } else {
        t->lastClickTime = now, t->lastClickX = e.x, t->lastClickY = e.y;
      }
    }
  });
  glfwSetScrollCallback(window, [](GLFWwindow* w, double, double dy) {
    WindowTab* t = tabOf(w);
    ClientEvent e;
    e.kind = ClientEvent::Kind::kWheel;
    e.x = t->cursorX, e.y = t->cursorY;
    e.wheelY = std::clamp(-dy * 100.0, -10000.0, 10000.0);  // the browser's deltaY: down is positive
    t->push(e);
  });
  glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int scancode, int action, int mods) {
    WindowTab* t = tabOf(w);
    ClientEvent e;
    if (key == GLFW_KEY_S && (mods & GLFW_MOD_CONTROL) && action == GLFW_PRESS) {
      e.kind = ClientEvent::Kind::kSave;
      return t->push(e);
    }
    e.kind = ClientEvent::Kind::kKey;
    e.key = keyName(key, scancode);
    if (e.key.empty() || e.key.size() > 32) return;
    e.down = action != GLFW_RELEASE;
    e.shift = (mods & GLFW_MOD_SHIFT) != 0;
    e.ctrl = (mods & GLFW_MOD_CONTROL) != 0;
    e.alt = (mods & GLFW_MOD_ALT) != 0;
    t->push(e);
  });
  glfwSetCharCallback(window, [](GLFWwindow* w, unsigned codepoint) {
    ClientEvent e;
    e.kind = ClientEvent::Kind::kText;
    appendUtf8(e.key, codepoint);
    tabOf(w)->push(e);
  });
}

// Draws `img` (top row first) over the whole framebuffer.
void drawFrame(const WindowGl& gl, GLFWwindow* window, const render::Image* img) {
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window, &fw, &fh);
  gl.viewport(0, 0, fw, fh);
  gl.clearColor(1, 1, 1, 1);
  gl.clear(kGlColorBufferBit);
  if (img && img->width > 0 && img->height > 0) {
    gl.pixelStorei(kGlUnpackAlignment, 1);
    gl.windowPos2i(0, fh);
    gl.pixelZoom(float(fw) / img->width, -float(fh) / img->height);
    gl.drawPixels(img->width, img->height, kGlRgba, kGlUnsignedByte, img->pixels.data());
  }
  glfwSwapBuffers(window);
}

struct GlfwSession {
  GLFWwindow* window = nullptr;
  ~GlfwSession() {
    if (window) glfwDestroyWindow(window);
    glfwTerminate();
  }
};

}  // namespace

bool windowSupported() noexcept {
  return true;
}

core::Status runWindow(const WindowOptions& options, Dataset dataset, const octomap::OcTree& tree,
                       const std::function<void(const std::string&)>& onOpen) {
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) {
    return core::Error{
        "no display: DISPLAY is not set, so no window can open (on a headless machine, run voxbench "
        "explore without --window and open its URL in a browser)"};
  }
  glfwSetErrorCallback(onGlfwError);
  if (!glfwInit()) {
    return core::Error{"no display: GLFW cannot start on DISPLAY=" + std::string(display) + " (" +
                       gGlfwError + "); without a display, run voxbench explore without --window"};
  }
  GlfwSession session;
  glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 2);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
  const std::string title = "voxbench explore: " + options.title;
  session.window = glfwCreateWindow(options.width, options.height, title.c_str(), nullptr, nullptr);
  if (!session.window)
    return core::Error{"cannot open a window on DISPLAY=" + std::string(display) + ": " + gGlfwError};
  glfwMakeContextCurrent(session.window);
  glfwSwapInterval(1);
  WindowGl gl;
  if (!gl.load()) return core::Error{"the window's GL context lacks glDrawPixels / glWindowPos2i (GL 1.4)"};

  ServerOptions loopOptions;
  loopOptions.gl = options.gl;
  loopOptions.scenesDir = options.scenesDir;
  auto loop = detail::FrameLoop::start(loopOptions, std::move(dataset), tree);
  if (!loop) return core::Error{"cannot make the explorer's GL context: " + loop.error().message};

  WindowTab tab;
  tab.loop = loop->get();
  tab.tab = (*loop)->openTab(
      [&tab](detail::Outgoing out) {
        {
          std::lock_guard lock(tab.mutex);
          if (out.image) {
            tab.frame = std::move(out.image);
            const json h = json::parse(*out.data, nullptr, false);
            tab.frameKind = h.is_object() ? h.value("kind", "") : "";
            tab.fresh = true;
          } else if (out.data) {
            const json m = json::parse(*out.data, nullptr, false);
            if (m.is_object() && m.value("t", "") == "scene") {
              tab.notes.push_back(m.contains("path")
                                      ? "saved " + m.value("path", "")
                                      : "cannot save: " + m.value("error", "no --scenes folder"));
            } else if (m.is_object() && m.value("t", "") == "error") {
              tab.notes.push_back("error: " + m.value("message", ""));
            }
          }
        }
        glfwPostEmptyEvent();
      },
      /*raw=*/true);
  glfwSetWindowUserPointer(session.window, &tab);
  installCallbacks(session.window);
  glfwSetWindowRefreshCallback(session.window, [](GLFWwindow* w) {
    std::lock_guard lock(tabOf(w)->mutex);
    tabOf(w)->fresh = true;
  });
  {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(session.window, &fw, &fh);
    ClientEvent size;
    size.kind = ClientEvent::Kind::kSize;
    size.width = std::clamp(fw, 16, kMaxFrameSide);
    size.height = std::clamp(fh, 16, kMaxFrameSide);
    tab.push(size);
  }
  drawFrame(gl, session.window, nullptr);

  void (*oldInt)(int) = SIG_DFL;
  void (*oldTerm)(int) = SIG_DFL;
  if (options.handleSignals) {
    gStopRequested = false;
    oldInt = std::signal(SIGINT, onStopSignal);
    oldTerm = std::signal(SIGTERM, onStopSignal);
  }
  bool opened = false, sharpShown = false;
  while (!glfwWindowShouldClose(session.window) && !gStopRequested.load()) {
    // Sleeps until an event or a frame arrives; the timeout only notices a signal.
    glfwWaitEventsTimeout(0.25);
    std::shared_ptr<const render::Image> frame;
    std::string kind;
    std::vector<std::string> notes;
    {
      std::lock_guard lock(tab.mutex);
      if (tab.fresh) frame = tab.frame, kind = tab.frameKind;
      tab.fresh = false;
      notes.swap(tab.notes);
    }
    for (const auto& n : notes) std::printf("voxbench explore: %s\n", n.c_str());
    if (frame) {
      drawFrame(gl, session.window, frame.get());
      if (!opened && onOpen) onOpen((*loop)->glDescription());
      opened = true;
      if (kind == "sharp" && !sharpShown) {
        std::printf("voxbench explore: the window shows a settled %dx%d frame\n", frame->width,
                    frame->height);
        sharpShown = true;
      }
    }
    if (!notes.empty() || frame) std::fflush(stdout);
  }
  if (options.handleSignals) {
    std::signal(SIGINT, oldInt);
    std::signal(SIGTERM, oldTerm);
  }
  (*loop)->closeTab(tab.tab);
  loop->reset();  // joins the GL thread before GLFW goes: no frame is delivered after this
  return {};
}

#endif

}  // namespace voxbench::explore
