// Scene helpers that need no GL.
#include <cmath>

#include "voxbench/render/scene.hpp"

namespace voxbench::render {
namespace {

// Boxes every `step` metres along the polyline `at(0..n-1)`, first and last included; `orient(i, t)`
// gives the box's roll, pitch and yaw at fraction t of segment i (i = n - 1, t = 0: the end).
template <typename At, typename Orient>
std::vector<BoxInstance> stepAlong(std::size_t n, At at, Orient orient, const core::BoxSize& size,
                                   Color color, double step) {
  std::vector<BoxInstance> boxes;
  if (n == 0 || !(step > 0.0)) return boxes;
  auto add = [&](const core::Vec3& p, std::size_t i, double t) {
    BoxInstance box;
    box.pose = orient(i, t);
    box.pose.x = p.x, box.pose.y = p.y, box.pose.z = p.z;
    box.size = size;
    box.color = color;
    boxes.push_back(box);
  };
  add(at(0), 0, 0.0);
  double carried = 0.0;  // distance since the last box
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const core::Vec3 a = at(i);
    const core::Vec3 b = at(i + 1);
    const double len =
        std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y) + (b.z - a.z) * (b.z - a.z));
    double s = step - carried;
    while (s < len) {
      const double t = s / len;
      add({a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t}, i, t);
      s += step;
    }
    carried = len - (s - step);
  }
  if (n > 1) add(at(n - 1), n - 1, 0.0);
  return boxes;
}

}  // namespace

std::vector<BoxInstance> boxesAlongPath(const std::vector<core::Vec3>& points, const core::BoxSize& size,
                                        Color color, double step) {
  // Segment i's heading and slope; the last point takes its incoming segment's. Pitch follows
  // planning/terrain.cpp: with R = Rz(yaw) Ry(pitch) Rx(roll), pitch = -atan(rise / run), so a
  // climbing box has its front raised.
  auto orient = [&](std::size_t i, double) {
    core::Pose p;
    const std::size_t a = i + 1 < points.size() ? i : (i > 0 ? i - 1 : 0);
    const std::size_t b = std::min(a + 1, points.size() - 1);
    const double dx = points[b].x - points[a].x, dy = points[b].y - points[a].y;
    p.yaw = std::atan2(dy, dx);
    p.pitch = -std::atan2(points[b].z - points[a].z, std::hypot(dx, dy));
    return p;
  };
  return stepAlong(
      points.size(), [&](std::size_t i) { return points[i]; }, orient, size, color, step);
}

std::vector<BoxInstance> boxesAlongPath(const std::vector<core::Pose>& poses, const core::BoxSize& size,
                                        Color color, double step) {
  auto orient = [&](std::size_t i, double t) {
    return i + 1 >= poses.size() ? poses[i] : core::interpolatePose(poses[i], poses[i + 1], t);
  };
  return stepAlong(
      poses.size(),
      [&](std::size_t i) {
        return core::Vec3{poses[i].x, poses[i].y, poses[i].z};
      },
      orient, size, color, step);
}

}  // namespace voxbench::render
