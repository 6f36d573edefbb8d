#pragma once
// voxbench::explore window: the explorer in a desktop window (GLFW) where a display exists, on
// the same frame loop and panels as the browser's tabs.
//
// Index:
//   WindowOptions - size, GL backend of the frame loop, scenes folder, signals.
//   runWindow()   - opens the window and runs until it is closed (or SIGINT / SIGTERM).
//
// The window is one more tab of the frame loop: GLFW's mouse, wheel, key and text events become
// the tab's events (the page's camera controls: left-drag orbits, right- or shift-drag pans, the
// wheel zooms, a double-click frames the map; Ctrl+S saves the scene), and its frames, the
// rendered pictures themselves, are drawn into the window. Nothing is drawn while nothing
// changes: the window waits for events. Call from the main thread.
#include <filesystem>
#include <functional>
#include <string>

#include "voxbench/core/error.hpp"
#include "voxbench/explore/server.hpp"
#include "voxbench/render/context.hpp"

namespace voxbench::explore {

struct WindowOptions {
  int width = 1280, height = 720;   // the window's size in pixels at the start
  std::filesystem::path scenesDir;  // "Save scene" (Ctrl+S) writes the scene scripts here
  render::ContextBackend gl = render::ContextBackend::kAuto;
  bool handleSignals = true;  // SIGINT / SIGTERM close the window
  std::string title;          // the window's title (after "voxbench explore: ")
};

/// Whether this build has the window (GLFW).
[[nodiscard]] bool windowSupported() noexcept;

/// Opens the window and serves it until it is closed. `onOpen` is called once the window shows,
/// with the frame loop's GL description. Errors: no display (DISPLAY unset, or the X server cannot
/// be reached), GLFW or the window's GL context cannot start, no frame-loop context.
[[nodiscard]] core::Status runWindow(const WindowOptions& options, Dataset dataset,
                                     const octomap::OcTree& tree,
                                     const std::function<void(const std::string&)>& onOpen = {});

}  // namespace voxbench::explore
