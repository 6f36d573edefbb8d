#pragma once
// voxbench::ui explorer: the scene of a map and stored benchmark trials, driven by widgets.
//
// Index:
//   TrialProblem / TrialRun / TrialData - plain data of a results database (the app fills it
//                   from bench::ResultStore; ui never links bench or OMPL).
//   ExplorerOptions - font and picture defaults.
//   Explorer        - owns the widget registry (View/..., Layers/..., Trial/..., Replay/...),
//                     builds render::Scene + camera from it and renders a frame, with the
//                     widget panels drawn by ImGui when Layers/UI is on.
//   plannerColor()  - 16 distinguishable planner colours (figures and renders agree).
//   arcLengthPose() - the pose at a fraction of a path's arc length (for Replay/Time).
//
// Widgets (see Explorer::create for ranges):
//   View/Camera/Mode (fit | orbit | top), View/Camera/Yaw, View/Camera/Pitch,
//   View/Camera/Distance (0 = fitted), View/Camera/PanX|PanY|PanZ (metres the orbit's target
//   moves from its fitted place; hidden from the panels, set by dragging), View/CutZ, Layers/Voxels,
//   Layers/Boxes, Layers/Paths, Layers/Legend, Layers/UI, Trial/Space, Trial/Problem, Trial/Run (-1 = first
//   exact run of each planner), Trial/Planners/<name>, Trial/GroundTruth, Replay/Robot, Replay/Time.
// Not thread-safe; the renderer's context must be current on the calling thread.
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "voxbench/core/error.hpp"
#include "voxbench/core/geometry.hpp"
#include "voxbench/render/camera.hpp"
#include "voxbench/render/image.hpp"
#include "voxbench/render/renderer.hpp"
#include "voxbench/render/scene.hpp"
#include "voxbench/render/voxel_mesh.hpp"
#include "voxbench/ui/overlay.hpp"
#include "voxbench/ui/widgets.hpp"

namespace octomap {
class OcTree;
}

namespace voxbench::ui {

/// A stored problem: start, goal and ground-truth path.
struct TrialProblem {
  std::string space;
  int index = 0;
  core::Pose start{}, goal{};
  std::vector<core::Pose> groundTruth;
};

/// A stored run's outcome and path. `status` is the runs.status value; `exact` is true when the
/// run found an exact solution (an approximate one is drawn and labelled as such).
struct TrialRun {
  std::string planner, space;
  int problem = 0, run = 0;
  int status = 0;
  bool exact = false;
  double length = 0.0;  // metres (0 when unsolved)
  std::vector<core::Pose> path;
};

/// What the explorer shows. `planners` in display (colour) order; `spaces` as stored.
struct TrialData {
  std::vector<std::string> spaces, planners;
  std::vector<TrialProblem> problems;
  std::vector<TrialRun> runs;
  core::BoxSize box{};
  std::string title;  // e.g. the database name
};

/// The colour of the planner at display index `i`: the eight Okabe-Ito colours, then eight of
/// Paul Tol's muted palette, so 16 planners get distinct colours (cycles after 16).
[[nodiscard]] render::Color plannerColor(std::size_t i) noexcept;

/// The pose at fraction `t` in [0, 1] of `path`'s arc length (xyz interpolated, yaw of the
/// segment, roll/pitch interpolated); the only pose of a 1-state path; a default pose if empty.
[[nodiscard]] core::Pose arcLengthPose(const std::vector<core::Pose>& path, double t);

/// Fonts and defaults.
struct ExplorerOptions {
  OverlayOptions overlay{};
};

class Explorer {
 public:
  /// Registers the widgets for `data` (one checkbox per planner) over the map `tree`.
  /// `renderer`'s context must stay current; `tree` must outlive the explorer.
  [[nodiscard]] static core::Result<std::unique_ptr<Explorer>> create(render::Renderer& renderer,
                                                                      const octomap::OcTree& tree,
                                                                      TrialData data,
                                                                      const ExplorerOptions& options = {});
  ~Explorer();
  Explorer(const Explorer&) = delete;
  Explorer& operator=(const Explorer&) = delete;

  /// The scene state.
  [[nodiscard]] WidgetRegistry& widgets() noexcept { return widgets_; }
  [[nodiscard]] const TrialData& data() const noexcept { return data_; }

  /// The selected problem (Trial/Space + Trial/Problem); an error lists the problems that exist.
  [[nodiscard]] core::Result<const TrialProblem*> selectedProblem() const;
  /// The runs drawn: per enabled planner, the run Trial/Run of the selected problem (or its
  /// first exact run when Trial/Run is -1). Errors when Trial/Run names a run that no enabled
  /// planner has, listing the runs that exist.
  [[nodiscard]] core::Result<std::vector<const TrialRun*>> selectedRuns() const;

  /// A View/CutZ that keeps everything up to half a metre above the highest state of the
  /// selected runs and problem (clamped to the widget's range): the robot's surroundings
  /// without the canopy above. The map's top when nothing is selected.
  [[nodiscard]] double suggestedCutZ() const;

  /// Renders one `width` x `height` frame of the current widget state.
  [[nodiscard]] core::Result<render::Image> render(int width, int height);

  /// Multisamples of the frames render() makes (4 by default; 1 for fast interactive frames).
  void setSamples(int samples) noexcept { samples_ = samples; }
  /// Keep the panels' overlay between frames, redrawn only where it changed
  /// (render::FrameOptions::keepOverlay; off by default, on for fast interactive frames).
  void setKeepOverlay(bool keep) noexcept { keepOverlay_ = keep; }

  /// The camera of the last frame rendered (a default camera before the first).
  [[nodiscard]] const render::Camera& lastCamera() const noexcept { return lastCamera_; }
  /// The overlay whose ImGui context draws the panels (an interactive caller feeds it input).
  [[nodiscard]] Overlay& overlay() noexcept { return *overlay_; }
  /// Extra ImGui content drawn after the widget panels while Layers/UI is on: called inside the
  /// overlay's frame with the frame's width and height. Empty to draw none.
  void setPanelHook(std::function<void(Overlay&, int, int)> hook) { panelHook_ = std::move(hook); }

 private:
  Explorer(render::Renderer& renderer, const octomap::OcTree& tree, TrialData data,
           std::unique_ptr<Overlay> overlay);
  [[nodiscard]] core::Status ensureMesh(double cutZ, int lod);

  render::Renderer& renderer_;
  const octomap::OcTree& tree_;
  TrialData data_;
  std::unique_ptr<Overlay> overlay_;
  WidgetRegistry widgets_;
  core::Aabb mapBounds_{};
  std::optional<std::pair<double, int>> meshKey_;
  render::Camera lastCamera_{};
  int samples_ = 4;
  bool keepOverlay_ = false;
  std::function<void(Overlay&, int, int)> panelHook_;
};

}  // namespace voxbench::ui
