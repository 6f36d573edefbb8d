// Camera math: look-at, orbit, frustum fitting and visibility checks.
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "voxbench/render/camera.hpp"

namespace voxbench::render {
namespace {

glm::dvec3 toGlm(const core::Vec3& v) {
  return {v.x, v.y, v.z};
}

std::array<glm::dvec3, 8> corners(const core::Aabb& b) {
  std::array<glm::dvec3, 8> c{};
  for (int i = 0; i < 8; ++i) {
    c[i] = {(i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z};
  }
  return c;
}

glm::dvec3 center(const core::Aabb& b) {
  return {(b.min.x + b.max.x) / 2, (b.min.y + b.max.y) / 2, (b.min.z + b.max.z) / 2};
}

double radius(const core::Aabb& b) {
  const auto s = b.size();
  return 0.5 * std::sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
}

// Direction from target to eye for an orbit (yaw, pitch).
glm::dvec3 orbitDirection(double yawDeg, double pitchDeg) {
  const double yaw = glm::radians(yawDeg), pitch = glm::radians(pitchDeg);
  return {std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch)};
}

}  // namespace

glm::mat4 Camera::viewMatrix() const {
  return glm::mat4(glm::lookAt(eye, target, up));
}

glm::mat4 Camera::projectionMatrix(double aspect) const {
  if (projection == Projection::kOrthographic) {
    const double h = orthoHeight / 2, w = h * aspect;
    return glm::mat4(glm::ortho(-w, w, -h, h, nearPlane, farPlane));
  }
  return glm::mat4(glm::perspective(glm::radians(fovYDeg), aspect, nearPlane, farPlane));
}

Camera orbitCamera(const OrbitView& view, double sceneRadius) {
  Camera cam;
  cam.target = toGlm(view.target);
  const glm::dvec3 dir = orbitDirection(view.yawDeg, view.pitchDeg);
  cam.eye = cam.target + dir * view.distance;
  // Straight down (|pitch| = 90): up along the yaw's forward direction to stay well defined.
  if (std::abs(std::abs(view.pitchDeg) - 90.0) < 1e-6) {
    const double yaw = glm::radians(view.yawDeg);
    cam.up = {-std::cos(yaw), -std::sin(yaw), 0.0};
  }
  cam.fovYDeg = view.fovYDeg;
  const double r = std::max(sceneRadius, 1e-3);
  cam.farPlane = view.distance + 2.0 * r + 1.0;
  cam.nearPlane = std::max(std::max(view.distance - 2.0 * r, 0.0), cam.farPlane * 1e-4);
  cam.nearPlane = std::max(cam.nearPlane, 0.01);
  return cam;
}

OrbitView fitOrbit(const core::Aabb& box, double aspect, double yawDeg, double pitchDeg, double fovYDeg,
                   double margin) {
  OrbitView view;
  const glm::dvec3 c = center(box);
  view.target = {c.x, c.y, c.z};
  view.yawDeg = yawDeg;
  view.pitchDeg = pitchDeg;
  view.fovYDeg = fovYDeg;
  const glm::dvec3 back = orbitDirection(yawDeg, pitchDeg);  // target -> eye
  const glm::dvec3 forward = -back;
  glm::dvec3 upHint{0, 0, 1};
  if (std::abs(forward.z) > 0.999)
    upHint = {-std::cos(glm::radians(yawDeg)), -std::sin(glm::radians(yawDeg)), 0};
  const glm::dvec3 right = glm::normalize(glm::cross(forward, upHint));
  const glm::dvec3 up = glm::cross(right, forward);
  const double tanY = std::tan(glm::radians(fovYDeg) / 2) / margin;
  const double tanX = tanY * aspect;
  double d = 0.0;
  for (const auto& p : corners(box)) {
    const glm::dvec3 q = p - c;
    const double depth = glm::dot(q, forward);  // depth relative to the target
    d = std::max(d, std::abs(glm::dot(q, right)) / tanX - depth);
    d = std::max(d, std::abs(glm::dot(q, up)) / tanY - depth);
  }
  view.distance = std::max(d, 1e-3);
  return view;
}

Camera topDownCamera(const core::Aabb& box, double aspect, double margin) {
  Camera cam;
  cam.projection = Projection::kOrthographic;
  const glm::dvec3 c = center(box);
  const auto s = box.size();
  cam.target = c;
  cam.eye = {c.x, c.y, box.max.z + std::max(1.0, s.z)};
  cam.up = {0.0, 1.0, 0.0};
  cam.orthoHeight = std::max({s.y, s.x / aspect, 1e-3}) * margin;
  cam.nearPlane = 0.01;
  cam.farPlane = (cam.eye.z - box.min.z) + 1.0;
  return cam;
}

Camera frameCamera(const Framing& f) {
  if (f.mode == Framing::Mode::kTop) {
    Camera camera = topDownCamera(f.fit, f.aspect);
    camera.eye.z = std::max(camera.eye.z, f.scene.max.z + 1.0);
    camera.farPlane = camera.eye.z - f.scene.min.z + 1.0;
    return camera;
  }
  OrbitView view = fitOrbit(f.fit, f.aspect, f.yawDeg, f.pitchDeg, f.fovYDeg);
  if (f.target != nullptr) view.target = *f.target;
  if (f.distance > 0) view.distance = f.distance;
  const core::Vec3 size = f.scene.size();
  const double sceneRadius = 0.5 * std::sqrt(std::pow(size.x, 2) + std::pow(size.y, 2) + std::pow(size.z, 2));
  const glm::dvec3 target(view.target.x, view.target.y, view.target.z);
  const glm::dvec3 centre((f.scene.min.x + f.scene.max.x) / 2, (f.scene.min.y + f.scene.max.y) / 2,
                          (f.scene.min.z + f.scene.max.z) / 2);
  return orbitCamera(view, sceneRadius + glm::length(target - centre));
}

core::Aabb boundsOfPoints(std::span<const core::Vec3> points, double pad) {
  if (points.empty()) return {{-pad, -pad, -pad}, {pad, pad, pad}};
  constexpr double kInf = std::numeric_limits<double>::infinity();
  core::Aabb b{{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}};
  for (const auto& p : points) {
    b.min = {std::min(b.min.x, p.x), std::min(b.min.y, p.y), std::min(b.min.z, p.z)};
    b.max = {std::max(b.max.x, p.x), std::max(b.max.y, p.y), std::max(b.max.z, p.z)};
  }
  b.min = {b.min.x - pad, b.min.y - pad, b.min.z - pad};
  b.max = {b.max.x + pad, b.max.y + pad, b.max.z + pad};
  return b;
}

core::Aabb merge(const core::Aabb& a, const core::Aabb& b) {
  return {{std::min(a.min.x, b.min.x), std::min(a.min.y, b.min.y), std::min(a.min.z, b.min.z)},
          {std::max(a.max.x, b.max.x), std::max(a.max.y, b.max.y), std::max(a.max.z, b.max.z)}};
}

core::Status checkCamera(const Camera& camera, const core::Aabb& box, double aspect) {
  const glm::dvec3 dir = camera.target - camera.eye;
  if (glm::length(dir) < 1e-9) return core::Error{"camera: the eye and the target coincide"};
  if (glm::length(glm::cross(glm::normalize(dir), glm::normalize(camera.up))) < 1e-6) {
    return core::Error{"camera: the up vector is parallel to the view direction"};
  }
  if (!std::isfinite(aspect) || aspect <= 0) return core::Error{"camera: invalid aspect ratio"};
  const glm::dmat4 vp = glm::dmat4(camera.projectionMatrix(aspect)) * glm::dmat4(camera.viewMatrix());
  // Outside when all corners lie beyond one clip plane.
  std::array<int, 6> outside{};
  for (const auto& p : corners(box)) {
    const glm::dvec4 q = vp * glm::dvec4(p, 1.0);
    outside[0] += q.x < -q.w;
    outside[1] += q.x > q.w;
    outside[2] += q.y < -q.w;
    outside[3] += q.y > q.w;
    outside[4] += q.z < -q.w;
    outside[5] += q.z > q.w;
  }
  for (int n : outside) {
    if (n == 8) {
      return core::Error{"camera looks at nothing: the scene (" + std::to_string(radius(box) * 2) +
                         " m across) is outside the view; check --target, --yaw, --pitch, --distance"};
    }
  }
  return {};
}

}  // namespace voxbench::render
