// Scene helpers that need no GL.
#include <cmath>

#include "voxbench/render/scene.hpp"

namespace voxbench::render {

std::vector<BoxInstance> boxesAlongPath(const std::vector<core::Vec3>& points, const core::BoxSize& size,
                                        Color color, double step) {
  std::vector<BoxInstance> boxes;
  if (points.empty() || !(step > 0.0)) return boxes;
  auto yawAt = [&](std::size_t i) {
    const std::size_t a = i + 1 < points.size() ? i : (i > 0 ? i - 1 : 0);
    const std::size_t b = std::min(a + 1, points.size() - 1);
    return std::atan2(points[b].y - points[a].y, points[b].x - points[a].x);
  };
  auto add = [&](const core::Vec3& p, double yaw) {
    BoxInstance box;
    box.pose = {p.x, p.y, p.z, 0.0, 0.0, yaw};
    box.size = size;
    box.color = color;
    boxes.push_back(box);
  };
  add(points.front(), yawAt(0));
  double carried = 0.0;  // distance since the last box
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const core::Vec3& a = points[i];
    const core::Vec3& b = points[i + 1];
    const double len =
        std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y) + (b.z - a.z) * (b.z - a.z));
    double s = step - carried;
    while (s < len) {
      const double t = s / len;
      add({a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t}, yawAt(i));
      s += step;
    }
    carried = len - (s - step);
  }
  if (points.size() > 1) add(points.back(), yawAt(points.size() - 1));
  return boxes;
}

}  // namespace voxbench::render
