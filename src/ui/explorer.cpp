// The explorer: widgets -> scene + camera -> frame, with the widget panels drawn by ImGui.
#include "voxbench/ui/explorer.hpp"

#include <imgui.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace voxbench::ui {
namespace {

double dist(const core::Pose& a, const core::Pose& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

std::vector<core::Vec3> points(const std::vector<core::Pose>& path) {
  std::vector<core::Vec3> out;
  out.reserve(path.size());
  for (const auto& p : path) out.push_back({p.x, p.y, p.z});
  return out;
}

std::size_t plannerIndex(const TrialData& data, const std::string& planner) {
  const auto it = std::find(data.planners.begin(), data.planners.end(), planner);
  return static_cast<std::size_t>(it - data.planners.begin());
}

constexpr render::Color kGroundTruthColor = render::rgb(40, 40, 40);

}  // namespace

render::Color plannerColor(std::size_t i) noexcept {
  static constexpr render::Color kTol[8] = {render::rgb(51, 34, 136),  render::rgb(136, 204, 238),
                                            render::rgb(17, 119, 51),  render::rgb(153, 153, 51),
                                            render::rgb(136, 34, 85),  render::rgb(204, 102, 119),
                                            render::rgb(68, 170, 153), render::rgb(221, 204, 119)};
  i %= 16;
  return i < 8 ? render::okabeIto(i) : kTol[i - 8];
}

core::Pose arcLengthPose(const std::vector<core::Pose>& path, double t) {
  if (path.empty()) return {};
  if (path.size() == 1) return path.front();
  t = std::clamp(t, 0.0, 1.0);
  double total = 0;
  for (std::size_t i = 1; i < path.size(); ++i) total += dist(path[i - 1], path[i]);
  double target = t * total;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double seg = dist(path[i - 1], path[i]);
    if (target <= seg || i + 1 == path.size()) {
      const double u = seg > 0 ? std::clamp(target / seg, 0.0, 1.0) : 0.0;
      return core::interpolatePose(path[i - 1], path[i], u);
    }
    target -= seg;
  }
  return path.back();
}

Explorer::Explorer(render::Renderer& renderer, const octomap::OcTree& tree, TrialData data,
                   std::unique_ptr<Overlay> overlay)
    : renderer_(renderer), tree_(tree), data_(std::move(data)), overlay_(std::move(overlay)) {}

Explorer::~Explorer() = default;

core::Result<std::unique_ptr<Explorer>> Explorer::create(render::Renderer& renderer,
                                                         const octomap::OcTree& tree, TrialData data,
                                                         const ExplorerOptions& options) {
  auto overlay = Overlay::create(renderer, options.overlay);
  if (!overlay) return overlay.error();
  auto e =
      std::unique_ptr<Explorer>(new Explorer(renderer, tree, std::move(data), std::move(overlay.value())));
  e->mapBounds_ = render::occupiedBounds(tree);
  if (!(e->mapBounds_.min.x <= e->mapBounds_.max.x)) e->mapBounds_ = {{-1, -1, 0}, {1, 1, 1}};
  WidgetRegistry& w = e->widgets_;
  w.addEnum("View/Camera/Mode", {"fit", "orbit", "top"}, 0,
            "fit: orbit framing the problem; orbit: orbit framing the map; top: orthographic from above");
  w.addFloat("View/Camera/Yaw", -60.0, -180.0, 180.0, "azimuth of the eye, degrees from +x");
  w.addFloat("View/Camera/Pitch", 40.0, -10.0, 89.9, "elevation of the eye, degrees (positive looks down)");
  w.addFloat("View/Camera/Distance", 0.0, 0.0, 10000.0, "orbit distance in metres; 0 = fitted");
  for (const char* axis : {"X", "Y", "Z"}) {
    w.addFloat(std::string("View/Camera/Pan") + axis, 0.0, -100000.0, 100000.0,
               std::string("metres the orbit's target moves along ") + axis + " from its fitted place")
        .hidden = true;
  }
  const double zLo = std::floor(e->mapBounds_.min.z), zHi = std::ceil(e->mapBounds_.max.z + 1e-9);
  w.addFloat("View/CutZ", zHi, zLo, zHi, "hide voxels above this height (m)");
  w.addBool("Layers/Voxels", true, "the map");
  w.addBool("Layers/Boxes", true, "start and goal boxes");
  w.addBool("Layers/Paths", true, "the planners' paths");
  w.addBool("Layers/Legend", true, "the legend panel");
  w.addBool("Layers/UI", false, "these widget panels");
  std::vector<std::string> spaces = e->data_.spaces.empty() ? std::vector<std::string>{"-"} : e->data_.spaces;
  w.addEnum("Trial/Space", spaces, 0, "state space");
  int maxProblem = 0, maxRun = 0;
  for (const auto& p : e->data_.problems) maxProblem = std::max(maxProblem, p.index);
  for (const auto& r : e->data_.runs) maxRun = std::max(maxRun, r.run);
  w.addInt("Trial/Problem", 0, 0, maxProblem, "problem index in the space");
  w.addInt("Trial/Run", -1, -1, maxRun, "run index; -1 = each planner's first exact run");
  for (std::size_t i = 0; i < e->data_.planners.size(); ++i) {
    Widget& pw = w.addBool("Trial/Planners/" + e->data_.planners[i], true, "show this planner's path");
    pw.swatch = plannerColor(i);
  }
  w.addBool("Trial/GroundTruth", false, "the ground-truth path");
  w.addBool("Replay/Robot", false, "the robot box at Replay/Time along each path");
  w.addFloat("Replay/Time", 1.0, 0.0, 1.0, "fraction of each path's arc length");
  return e;
}

core::Result<const TrialProblem*> Explorer::selectedProblem() const {
  const std::string& space = widgets_.getEnum("Trial/Space");
  const long long index = widgets_.getInt("Trial/Problem");
  std::string have;
  for (const auto& p : data_.problems) {
    if (p.space != space) continue;
    if (p.index == index) return &p;
    have += (have.empty() ? "" : ", ") + std::to_string(p.index);
  }
  return core::Error{"no problem " + std::to_string(index) + " in space " + space +
                     (have.empty() ? std::string(" (the space has no problems)") : "; problems: " + have)};
}

core::Result<std::vector<const TrialRun*>> Explorer::selectedRuns() const {
  auto problem = selectedProblem();
  if (!problem) return problem.error();
  const long long runIndex = widgets_.getInt("Trial/Run");
  std::vector<const TrialRun*> out;
  std::set<int> existing;
  for (const auto& planner : data_.planners) {
    if (!widgets_.getBool("Trial/Planners/" + planner)) continue;
    const TrialRun* chosen = nullptr;
    for (const auto& r : data_.runs) {
      if (r.planner != planner || r.space != (*problem)->space || r.problem != (*problem)->index) continue;
      existing.insert(r.run);
      if (runIndex >= 0 ? r.run == runIndex : (r.exact && (!chosen || r.run < chosen->run))) chosen = &r;
    }
    if (chosen) out.push_back(chosen);
  }
  if (runIndex >= 0 && out.empty()) {
    std::string have;
    for (int r : existing) have += (have.empty() ? "" : ", ") + std::to_string(r);
    return core::Error{"no run " + std::to_string(runIndex) + " of problem " +
                       std::to_string((*problem)->index) + " in space " + (*problem)->space +
                       " for the planners shown" +
                       (have.empty() ? std::string(" (no runs stored)") : "; runs: " + have)};
  }
  return out;
}

double Explorer::suggestedCutZ() const {
  const Widget* cut = widgets_.find("View/CutZ");
  double top = -INFINITY;
  auto problem = selectedProblem();
  if (problem) {
    top = std::max({top, (*problem)->start.z, (*problem)->goal.z});
    auto runs = selectedRuns();
    if (runs) {
      for (const TrialRun* r : *runs) {
        for (const auto& p : r->path) top = std::max(top, p.z);
      }
    }
  }
  if (!std::isfinite(top)) return cut->max;
  return std::clamp(std::ceil((top + 0.5 * data_.box.z + 0.5) * 10.0) / 10.0, cut->min, cut->max);
}

core::Status Explorer::ensureMesh(double cutZ, int lod) {
  if (meshKey_ && meshKey_->first == cutZ && meshKey_->second == lod) return {};
  render::VoxelMeshOptions o;
  o.cutAboveZ = cutZ;
  o.lodLevel = lod;
  auto mesh = render::buildVoxelMesh(tree_, o);
  if (!mesh) return mesh.error();
  if (auto st = renderer_.setMap(*mesh); !st) return st;
  meshKey_ = std::pair{cutZ, lod};
  return {};
}

core::Result<render::Image> Explorer::render(int width, int height) {
  const WidgetRegistry& w = widgets_;
  render::Scene scene;
  scene.showMap = w.getBool("Layers/Voxels");
  const TrialProblem* problem = nullptr;
  std::vector<const TrialRun*> runs;
  if (!data_.problems.empty()) {
    auto p = selectedProblem();
    if (!p) return p.error();
    problem = *p;
    auto r = selectedRuns();
    if (!r) return r.error();
    runs = std::move(r.value());
  }
  std::vector<core::Vec3> focus;
  std::vector<LegendEntry> legend;
  const double replayT = w.getFloat("Replay/Time");
  const bool robot = w.getBool("Replay/Robot");
  auto addPath = [&](const std::vector<core::Pose>& path, const std::string& label, render::Color color) {
    render::PathLayer layer;
    layer.label = label;
    layer.points = points(path);
    layer.color = color;
    focus.insert(focus.end(), layer.points.begin(), layer.points.end());
    if (robot && !path.empty()) {
      render::Color c = color;
      c.a = 0.9f;
      scene.boxes.push_back({arcLengthPose(path, replayT), data_.box, c});
    }
    legend.push_back({label, color});
    scene.paths.push_back(std::move(layer));
  };
  if (problem) {
    if (w.getBool("Layers/Paths")) {
      for (const TrialRun* r : runs) {
        char label[160];
        if (r->length > 0) {
          std::snprintf(label, sizeof label, "%s%s  %.1f m", r->planner.c_str(), r->exact ? "" : " (approx.)",
                        r->length);
        } else {
          std::snprintf(label, sizeof label, "%s%s", r->planner.c_str(), r->exact ? "" : " (approx.)");
        }
        addPath(r->path, label, plannerColor(plannerIndex(data_, r->planner)));
      }
    }
    if (w.getBool("Trial/GroundTruth") && !problem->groundTruth.empty()) {
      addPath(problem->groundTruth, "ground truth", kGroundTruthColor);
    }
    focus.push_back({problem->start.x, problem->start.y, problem->start.z});
    focus.push_back({problem->goal.x, problem->goal.y, problem->goal.z});
    if (w.getBool("Layers/Boxes")) {
      scene.boxes.push_back({problem->start, data_.box, render::kStartColor});
      scene.boxes.push_back({problem->goal, data_.box, render::kGoalColor});
      legend.push_back({"start", render::kStartColor, true});
      legend.push_back({"goal", render::kGoalColor, true});
    }
  }

  const double aspect = static_cast<double>(width) / height;
  const double boxPad =
      0.5 * std::sqrt(data_.box.x * data_.box.x + data_.box.y * data_.box.y + data_.box.z * data_.box.z);
  const double cutZ = w.getFloat("View/CutZ");
  core::Aabb mapBox = mapBounds_;
  mapBox.max.z = std::max(mapBox.min.z, std::min(mapBox.max.z, cutZ));
  core::Aabb sceneBox = focus.empty() ? mapBox : render::merge(mapBox, render::boundsOfPoints(focus, boxPad));
  const core::Aabb problemBox =
      focus.empty() ? mapBox : render::boundsOfPoints(focus, std::max(2.0 * boxPad, 1.0));
  const std::string& mode = w.getEnum("View/Camera/Mode");
  // With a legend at the top right, frame the scene in the left 70% of the image.
  const bool showLegend = w.getBool("Layers/Legend") && !legend.empty() && !w.getBool("Layers/UI");
  render::Framing framing;
  framing.mode = mode == "top" ? render::Framing::Mode::kTop : render::Framing::Mode::kOrbit;
  framing.fit = mode == "top" ? sceneBox : mode == "fit" ? problemBox : mapBox;
  framing.scene = sceneBox;
  framing.aspect = showLegend ? aspect * 0.7 : aspect;
  framing.yawDeg = w.getFloat("View/Camera/Yaw");
  framing.pitchDeg = w.getFloat("View/Camera/Pitch");
  framing.distance = w.getFloat("View/Camera/Distance");
  // View/Camera/Pan* move the orbit's target from the fit box's centre (top: the whole view).
  const core::Vec3 pan{w.getFloat("View/Camera/PanX"), w.getFloat("View/Camera/PanY"),
                       w.getFloat("View/Camera/PanZ")};
  const core::Vec3 pannedTarget{(framing.fit.min.x + framing.fit.max.x) / 2 + pan.x,
                                (framing.fit.min.y + framing.fit.max.y) / 2 + pan.y,
                                (framing.fit.min.z + framing.fit.max.z) / 2 + pan.z};
  if (pan.x != 0 || pan.y != 0 || pan.z != 0) framing.target = &pannedTarget;
  render::Camera camera = render::frameCamera(framing);
  if (framing.mode == render::Framing::Mode::kTop) {
    camera.eye += glm::dvec3(pan.x, pan.y, 0.0);
    camera.target += glm::dvec3(pan.x, pan.y, 0.0);
    if (framing.distance > 0) camera.orthoHeight = framing.distance;
  }
  if (showLegend) {
    const glm::dvec3 forward = glm::normalize(camera.target - camera.eye);
    const glm::dvec3 right = glm::normalize(glm::cross(forward, camera.up));
    const double visibleWidth = camera.projection == render::Projection::kPerspective
                                    ? 2.0 * glm::length(camera.target - camera.eye) *
                                          std::tan(glm::radians(camera.fovYDeg) / 2) * aspect
                                    : camera.orthoHeight * aspect;
    camera.eye += right * (0.15 * visibleWidth);
    camera.target += right * (0.15 * visibleWidth);
  }
  if (auto st = render::checkCamera(camera, sceneBox, aspect); !st) return st.error();
  lastCamera_ = camera;
  if (scene.showMap) {
    const int lod =
        render::chooseLodLevel(tree_.getResolution(), glm::length(camera.target - camera.eye),
                               camera.projection == render::Projection::kPerspective ? camera.fovYDeg : 0.0,
                               camera.orthoHeight, height);
    if (auto st = ensureMesh(cutZ, lod); !st) return st.error();
  }

  render::FrameOptions frame;
  frame.width = width;
  frame.height = height;
  frame.samples = samples_;
  frame.keepOverlay = keepOverlay_;
  if (auto st = renderer_.beginFrame(frame); !st) return st.error();
  renderer_.drawScene(scene, camera);
  const bool ui = w.getBool("Layers/UI");
  if (ui || showLegend) {
    std::string title = data_.title;
    if (problem) {
      title += (title.empty() ? "" : ": ") + problem->space + ", problem " + std::to_string(problem->index);
    }
    auto st = overlay_->draw(width, height, [&](Overlay& o) {
      if (!title.empty()) o.title(title);
      // With the panels shown, the Trial panel's colour swatches are the legend.
      if (showLegend && !ui) o.legend(legend, Corner::kTopRight);
      if (ui) {
        const float pad = o.fontSize() * 0.5f;
        ImGui::GetStyle().Alpha = 1.0f;
        widgets_.drawPanels(static_cast<float>(width), pad, o.fontSize() * 2.2f, {"Trial"});
        if (panelHook_) panelHook_(o, width, height);
      }
    });
    if (!st) return st.error();
  }
  return renderer_.endFrame();
}

}  // namespace voxbench::ui
