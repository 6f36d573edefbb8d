// The frame header and its pick points: drawn paths projected into the frame, their segments
// binned in a 16-pixel grid so that each candidate point only meets the segments near it.
#include "frame_header.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

namespace voxbench::explore::detail {
namespace {

using json = nlohmann::json;

double pointSegmentDistance(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

// The segments of drawn paths binned by the cells of a frame they pass through, to find the
// segments near a point without visiting every segment of every path.
class SegmentGrid {
 public:
  static constexpr double kCell = 16.0;  // pixels

  SegmentGrid(const std::vector<ScreenPath>& paths, int width, int height, double reach)
      : cols_(std::max(1, static_cast<int>(std::ceil(width / kCell)))),
        rows_(std::max(1, static_cast<int>(std::ceil(height / kCell)))),
        cells_(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_)) {
    // A segment within `reach` of a point in the frame has its part near the point inside
    // the frame grown by `reach` (plus a margin): clip to it, then bin the clipped part in
    // pieces of at most a cell, each under every cell its bounding box touches.
    const double m = reach + 2.0;
    const glm::dvec2 lo(-m, -m), hi(width + m, height + m);
    for (std::size_t p = 0; p < paths.size(); ++p) {
      const auto& pts = paths[p].points;
      for (std::size_t i = 1; i < pts.size(); ++i) {
        if (!pts[i - 1] || !pts[i]) continue;
        glm::dvec2 a = *pts[i - 1], b = *pts[i];
        if (!clip(a, b, lo, hi)) continue;
        const int pieces = std::max(1, static_cast<int>(std::ceil(glm::length(b - a) / kCell)));
        for (int k = 0; k < pieces; ++k) {
          const glm::dvec2 u = glm::mix(a, b, double(k) / pieces), v = glm::mix(a, b, double(k + 1) / pieces);
          forCells(glm::min(u, v), glm::max(u, v), [&](std::vector<Entry>& cell) {
            const Entry e{static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(i)};
            if (cell.empty() || !(cell.back().path == e.path && cell.back().segment == e.segment))
              cell.push_back(e);
          });
        }
      }
    }
  }

  // Calls f(path, segment) (segment i joins points i - 1 and i) for each binned segment that
  // may pass within `reach` of p (a superset; a segment may come more than once).
  template <typename F>
  void near(glm::dvec2 p, double reach, F&& f) {
    forCells(p - (reach + 1.0), p + (reach + 1.0), [&](std::vector<Entry>& cell) {
      for (const Entry& e : cell) f(e.path, e.segment);
    });
  }

 private:
  struct Entry {
    std::uint32_t path, segment;
  };

  // Liang-Barsky: clips segment ab to the box [lo, hi]; false when nothing is left.
  static bool clip(glm::dvec2& a, glm::dvec2& b, glm::dvec2 lo, glm::dvec2 hi) {
    double t0 = 0.0, t1 = 1.0;
    const glm::dvec2 d = b - a;
    for (int axis = 0; axis < 2; ++axis) {
      for (const auto& [q, r] :
           {std::pair{-d[axis], a[axis] - lo[axis]}, std::pair{d[axis], hi[axis] - a[axis]}}) {
        if (q == 0.0) {
          if (r < 0.0) return false;
          continue;
        }
        const double t = r / q;
        if (q < 0.0) {
          if (t > t1) return false;
          t0 = std::max(t0, t);
        } else {
          if (t < t0) return false;
          t1 = std::min(t1, t);
        }
      }
    }
    const glm::dvec2 start = a + t0 * d;
    b = a + t1 * d;
    a = start;
    return true;
  }

  template <typename F>
  void forCells(glm::dvec2 lo, glm::dvec2 hi, F&& f) {
    auto index = [](double v, int n) {
      return std::clamp(static_cast<int>(std::floor(v / kCell)), 0, n - 1);
    };
    for (int y = index(lo.y, rows_), y1 = index(hi.y, rows_); y <= y1; ++y) {
      for (int x = index(lo.x, cols_), x1 = index(hi.x, cols_); x <= x1; ++x) {
        f(cells_[static_cast<std::size_t>(y) * static_cast<std::size_t>(cols_) +
                 static_cast<std::size_t>(x)]);
      }
    }
  }

  int cols_, rows_;
  std::vector<std::vector<Entry>> cells_;
};

}  // namespace

json widgetValue(const ui::Widget& w) {
  switch (w.type) {
    case ui::WidgetType::kBool:
      return w.boolValue;
    case ui::WidgetType::kInt:
      return w.intValue;
    case ui::WidgetType::kFloat:
      return w.floatValue;
    case ui::WidgetType::kEnum:
      return w.choices[w.enumIndex];
  }
  return nullptr;
}

std::vector<ScreenPath> screenPaths(ui::Explorer& explorer, int width, int height) {
  std::vector<ScreenPath> out;
  auto runs = explorer.selectedRuns();
  if (!runs || !explorer.widgets().getBool("Layers/Paths")) return out;
  const render::Camera& cam = explorer.lastCamera();
  const glm::dmat4 vp =
      glm::dmat4(cam.projectionMatrix(double(width) / height)) * glm::dmat4(cam.viewMatrix());
  for (const ui::TrialRun* r : *runs) {
    ScreenPath sp{r->planner, {}};
    for (const core::Pose& p : r->path) {
      const glm::dvec4 c = vp * glm::dvec4(p.x, p.y, p.z, 1.0);
      if (c.w <= 1e-9) {
        sp.points.push_back(std::nullopt);  // behind the camera
        continue;
      }
      sp.points.emplace_back(glm::dvec2((c.x / c.w * 0.5 + 0.5) * width, (0.5 - c.y / c.w * 0.5) * height));
    }
    out.push_back(std::move(sp));
  }
  return out;
}

std::string pickPath(const std::vector<ScreenPath>& paths, glm::dvec2 p) {
  double best = 10.0;  // pixels
  std::string chosen;
  for (const ScreenPath& sp : paths) {
    for (std::size_t i = 1; i < sp.points.size(); ++i) {
      if (!sp.points[i - 1] || !sp.points[i]) continue;
      const double d = pointSegmentDistance(p, *sp.points[i - 1], *sp.points[i]);
      if (d < best) best = d, chosen = sp.planner;
    }
  }
  return chosen;
}

json pickPoints(const std::vector<ScreenPath>& drawn, int width, int height) {
  json paths = json::object();
  const glm::dvec2 centre(width / 2.0, height / 2.0);
  constexpr double kApart = 6.0;  // pixels from every other planner's path
  SegmentGrid grid(drawn, width, height, kApart);
  for (const ScreenPath& sp : drawn) {
    std::optional<glm::dvec2> best;
    for (std::size_t i = 1; i < sp.points.size(); ++i) {
      if (!sp.points[i - 1] || !sp.points[i]) continue;
      for (double f : {0.0, 0.25, 0.5, 0.75}) {
        const glm::dvec2 p = glm::mix(*sp.points[i - 1], *sp.points[i], f);
        if (p.x < 0 || p.y < 0 || p.x >= width || p.y >= height) continue;
        if (best && glm::length(p - centre) >= glm::length(*best - centre)) continue;
        // Only where a click picks this path: away from every other drawn path.
        bool alone = true;
        grid.near(p, kApart, [&](std::size_t o, std::size_t s) {
          const ScreenPath& other = drawn[o];
          if (alone && &other != &sp && other.planner != sp.planner &&
              pointSegmentDistance(p, *other.points[s - 1], *other.points[s]) < kApart)
            alone = false;
        });
        if (alone) best = p;
      }
    }
    if (best) paths[sp.planner] = {std::round(best->x), std::round(best->y)};
  }
  return paths;
}

json frameHeader(ui::Explorer& explorer, const FrameInfo& info) {
  const ui::WidgetRegistry& w = explorer.widgets();
  json values = json::object();
  for (const ui::Widget& widget : w.widgets()) values[widget.path] = widgetValue(widget);
  // The point of each drawn path nearest the frame's centre where a click picks it.
  json paths =
      pickPoints(screenPaths(explorer, info.viewWidth, info.viewHeight), info.viewWidth, info.viewHeight);
  const render::Camera& c = explorer.lastCamera();
  return {{"seq", info.seq},
          {"kind", info.kind},
          {"frame", info.frame},
          {"w", info.imageWidth},
          {"h", info.imageHeight},
          {"renderMs", info.renderMs},
          {"encodeMs", info.encodeMs},
          {"eye", {c.eye.x, c.eye.y, c.eye.z}},
          {"target", {c.target.x, c.target.y, c.target.z}},
          {"values", std::move(values)},
          {"playing", info.playing},
          {"selected", w.getEnum("Trial/Selected")},
          {"status", std::string(info.status)},
          {"paths", std::move(paths)}};
}

}  // namespace voxbench::explore::detail
