#pragma once
// voxbench::render scenes: what to draw, as plain data.
//
// Index:
//   BoxInstance - the robot box at a pose (start, goal, or along a path).
//   PathLayer   - one planner's path: a polyline with a colour and a legend label.
//   SceneStyle  - colour range of heights, line width, cell edges (the background is a
//                 FrameOptions setting: it is cleared before any scene is drawn).
//   Scene       - the map switch, boxes and paths of one picture.
//   boxesAlongPath() - robot boxes every `step` metres along a path: from points, heading and
//                      pitched by the path's travel; from poses, oriented as the poses are.
//
// The map itself is uploaded once with Renderer::setMap(); a Scene only says whether to show it.
#include <limits>
#include <string>
#include <vector>

#include "voxbench/core/geometry.hpp"
#include "voxbench/render/color.hpp"

namespace voxbench::render {

/// A robot box: centre pose (R = Rz(yaw) Ry(pitch) Rx(roll)), full extents and colour. The
/// body's front (+x) face is drawn lighter so the heading reads.
struct BoxInstance {
  core::Pose pose{};
  core::BoxSize size{};
  Color color = kStartColor;
};

/// One polyline, drawn as a thick anti-aliased line with a white halo; hidden parts are
/// drawn faint when `showOccluded`.
struct PathLayer {
  std::string label;
  std::vector<core::Vec3> points;
  Color color = okabeIto(0);
  bool showOccluded = true;
};

/// Appearance shared by all layers.
struct SceneStyle {
  /// Heights mapped to the ends of viridis; NaN = the map mesh's z extent.
  double colorMinZ = std::numeric_limits<double>::quiet_NaN();
  double colorMaxZ = std::numeric_limits<double>::quiet_NaN();
  /// Path line width in pixels; 0 = automatic (image height / 270, at least 2).
  float lineWidthPx = 0.0f;
  /// Darkness of the cell-edge lines on the map, 0 (none) to 1.
  float edgeStrength = 0.3f;
};

/// Everything one picture shows besides the overlay.
struct Scene {
  bool showMap = true;
  std::vector<BoxInstance> boxes;
  std::vector<PathLayer> paths;
  SceneStyle style;
};

/// Boxes every `step` metres along `points` (first and last included), in `color`. Each box
/// takes its segment's direction: yaw its heading, pitch = -atan(rise / run) (the terrain
/// model's sign: a climbing box has its front raised), roll 0. The last box takes the last
/// segment's.
[[nodiscard]] std::vector<BoxInstance> boxesAlongPath(const std::vector<core::Vec3>& points,
                                                      const core::BoxSize& size, Color color, double step);

/// The same steps along the positions of `poses`, each box oriented as the poses at its
/// segment's ends, interpolated (roll and pitch linearly, yaw along the shorter turn): the
/// stored tilted poses of a terrain trial are drawn as stored.
[[nodiscard]] std::vector<BoxInstance> boxesAlongPath(const std::vector<core::Pose>& poses,
                                                      const core::BoxSize& size, Color color, double step);

}  // namespace voxbench::render
