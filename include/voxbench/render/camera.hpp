#pragma once
// voxbench::render cameras: orbit, top-down orthographic, and auto-fit to a box.
//
// Index:
//   Projection      - perspective or orthographic.
//   Camera          - eye/target/up and lens; view and projection matrices (right-handed, z up).
//   OrbitView       - target, yaw, pitch, distance, fov: the widgets a person turns.
//   orbitCamera()   - an OrbitView as a Camera.
//   fitOrbit()      - the OrbitView at given yaw/pitch/fov whose frustum just contains a box.
//   topDownCamera() - orthographic, looking straight down at a box, x right and y up.
//   boundsOfPoints()- the Aabb of points (for fitting to a problem or paths).
//   Framing / frameCamera() - the one framing rule of `render` and the explorer: a top-down or
//                     orbit camera that frames a box and keeps a whole scene within its planes.
//   checkCamera()   - errors when nothing of a box is in view or the eye sits inside it badly.
//
// All functions are pure and thread-safe. Angles in degrees, distances in metres.
#include <glm/glm.hpp>

#include <span>

#include "voxbench/core/error.hpp"
#include "voxbench/core/geometry.hpp"

namespace voxbench::render {

enum class Projection { kPerspective, kOrthographic };

/// A look-at camera. `orthoHeight` is the visible height (m) of an orthographic view.
struct Camera {
  Projection projection = Projection::kPerspective;
  glm::dvec3 eye{10.0, 10.0, 10.0};
  glm::dvec3 target{0.0, 0.0, 0.0};
  glm::dvec3 up{0.0, 0.0, 1.0};
  double fovYDeg = 40.0;
  double orthoHeight = 10.0;
  double nearPlane = 0.05;
  double farPlane = 1000.0;

  /// World-to-eye matrix.
  [[nodiscard]] glm::mat4 viewMatrix() const;
  /// Eye-to-clip matrix for an image of aspect ratio width/height.
  [[nodiscard]] glm::mat4 projectionMatrix(double aspect) const;
};

/// An orbit around `target`: the eye sits at azimuth `yawDeg` (from +x, counter-clockwise seen
/// from above) and elevation `pitchDeg` (positive = looking down), `distance` away.
struct OrbitView {
  core::Vec3 target{};
  double yawDeg = -60.0;
  double pitchDeg = 35.0;
  double distance = 10.0;
  double fovYDeg = 40.0;
};

/// The camera of an orbit view; near/far planes are sized from `sceneRadius` (m) around target.
[[nodiscard]] Camera orbitCamera(const OrbitView& view, double sceneRadius = 0.0);

/// The orbit view looking at the centre of `box` from (yaw, pitch) whose distance is the
/// smallest that keeps all eight corners inside the frustum, times `margin`.
[[nodiscard]] OrbitView fitOrbit(const core::Aabb& box, double aspect, double yawDeg = -60.0,
                                 double pitchDeg = 35.0, double fovYDeg = 40.0, double margin = 1.05);

/// Orthographic camera straight down on `box` (x to the right, y up in the image), fitted
/// with `margin`.
[[nodiscard]] Camera topDownCamera(const core::Aabb& box, double aspect, double margin = 1.05);

/// The Aabb of `points`, grown by `pad` on every side (an empty span gives a pad-sized box at 0).
[[nodiscard]] core::Aabb boundsOfPoints(std::span<const core::Vec3> points, double pad = 0.0);

/// The smallest Aabb containing both boxes.
[[nodiscard]] core::Aabb merge(const core::Aabb& a, const core::Aabb& b);

/// What a view frames. `fit` is the box the view is fitted to; `scene` is everything drawn (the
/// near/far planes and the top view's height keep it all). Yaw, pitch and fov as in OrbitView.
struct Framing {
  enum class Mode { kOrbit, kTop };
  Mode mode = Mode::kOrbit;
  core::Aabb fit{}, scene{};
  double aspect = 1.0;
  double yawDeg = -60.0, pitchDeg = 35.0, fovYDeg = 40.0;
  const core::Vec3* target = nullptr;  // orbit: look here instead of at the fit box's centre
  double distance = 0.0;               // orbit: this distance instead of the fitted one (0 = fitted)
};

/// The camera of `framing`: topDownCamera() of the fit box with its eye above the scene, or
/// fitOrbit() with the overrides, its planes sized to the scene as seen from the target.
[[nodiscard]] Camera frameCamera(const Framing& framing);

/// Errors when `box` is entirely outside the view frustum ("looking at nothing") or the
/// camera is degenerate (eye == target, up parallel to the view direction).
[[nodiscard]] core::Status checkCamera(const Camera& camera, const core::Aabb& box, double aspect);

}  // namespace voxbench::render
