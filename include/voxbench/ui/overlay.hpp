#pragma once
// voxbench::ui overlay: Dear ImGui panels (title, legend, metrics table) drawn into a render
// frame, with no platform backend (display size and time step are set by hand).
//
// Index:
//   OverlayOptions - font file and size.
//   LegendEntry    - one coloured swatch with a label.
//   MetricsTable   - column headers and rows of pre-formatted cells.
//   Overlay        - owns an ImGui context and its font atlas; draw(width, height, build) runs
//                    `build` (which calls title()/legend()/metrics()/drawList()) and draws the
//                    result into the renderer's current frame.
//
// An Overlay is tied to the Renderer whose atlas texture it uploaded. Not thread-safe; one
// Overlay per thread (each has its own ImGui context and makes it current in begin()).
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "voxbench/core/error.hpp"
#include "voxbench/render/color.hpp"
#include "voxbench/render/renderer.hpp"

struct ImDrawList;
struct ImGuiContext;

namespace voxbench::ui {

/// Font settings. A missing font file is an error (a silent fallback would change figures).
struct OverlayOptions {
  std::string fontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  /// Font size in pixels; 0 = automatic: image height / 38, clamped to [13, 96].
  float fontSizePx = 0.0f;
};

/// One legend row: a colour swatch (a thick line for paths, a square for boxes) and a label.
struct LegendEntry {
  std::string label;
  render::Color color;
  bool box = false;
};

/// A table: headers and rows of already formatted cells (rows may be shorter than headers).
struct MetricsTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
};

/// Where a panel sits.
enum class Corner { kTopLeft, kTopRight, kBottomLeft, kBottomRight };

/// ImGui panels drawn on top of a render frame.
class Overlay {
 public:
  /// Creates an ImGui context; fonts are built on the first begin() (they depend on the size).
  [[nodiscard]] static core::Result<std::unique_ptr<Overlay>> create(render::Renderer& renderer,
                                                                     const OverlayOptions& options = {});
  ~Overlay();
  Overlay(const Overlay&) = delete;
  Overlay& operator=(const Overlay&) = delete;

  /// Builds the panels of a `width` x `height` frame with `build` and draws them into the
  /// renderer's current frame (between Renderer::beginFrame and endFrame). `build` runs twice:
  /// ImGui sizes auto-fitting panels on a first, discarded frame, so a single headless frame
  /// looks like a settled interactive one. Errors when the font cannot be loaded.
  [[nodiscard]] core::Status draw(int width, int height, const std::function<void(Overlay&)>& build);
  /// A centred title at the top of the image.
  void title(std::string_view text);
  /// A legend panel with one swatch per entry.
  void legend(const std::vector<LegendEntry>& entries, Corner corner = Corner::kTopRight);
  /// A table panel of metrics.
  void metrics(const MetricsTable& table, Corner corner = Corner::kBottomLeft);
  /// The foreground draw list, for custom 2D drawing (plots) in pixels, top-left origin.
  [[nodiscard]] ImDrawList& drawList();
  /// The font size in pixels used by this frame.
  [[nodiscard]] float fontSize() const noexcept { return fontSize_; }
  /// Called before each ImGui frame, with this overlay's ImGui context current: an interactive
  /// caller sets ImGui::GetIO()'s mouse and keys there (one input step per frame). Empty = none.
  void setInputHook(std::function<void()> hook) { inputHook_ = std::move(hook); }

 private:
  void newFrame(int width, int height);
  Overlay(render::Renderer& renderer, OverlayOptions options);
  core::Status buildFont(float size);

  render::Renderer& renderer_;
  OverlayOptions options_;
  ImGuiContext* context_ = nullptr;
  float fontSize_ = 0.0f;
  int width_ = 0, height_ = 0;
  int panelCount_ = 0;
  std::function<void()> inputHook_;
};

}  // namespace voxbench::ui
