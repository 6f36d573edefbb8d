#include "visibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <vector>

namespace voxbench::bounds {
namespace {

constexpr double kEps = 1e-9;

// A corner is tangent-compatible with a direction (dx, dy) when the line through it along that
// direction does not enter its blocked quadrant: NE or SW blocked needs dx * dy <= 0, NW or SE
// blocked needs dx * dy >= 0.
enum class Tangent : std::uint8_t { kNeSw, kNwSe };

bool tangent(Tangent t, double dx, double dy) noexcept {
  const double p = dx * dy;
  return t == Tangent::kNeSw ? p <= 0 : p >= 0;
}

}  // namespace

bool lineOfSight(const Grid& g, double ax, double ay, double bx, double by, double& work) {
  const double dx = bx - ax, dy = by - ay;
  // A segment along a grid line passes where either side is free.
  auto alongLine = [&](double fixed, double lo, double hi, bool vertical) {
    const double r = std::round(fixed);
    const bool onLine = std::abs(fixed - r) < kEps;
    const int a = static_cast<int>(std::floor(lo + kEps)), b = static_cast<int>(std::ceil(hi - kEps));
    const int line = onLine ? static_cast<int>(r) : static_cast<int>(std::floor(fixed));
    for (int k = a; k < b; ++k) {
      work += 1;
      const bool first =
          vertical ? g.isBlocked(line - (onLine ? 1 : 0), k) : g.isBlocked(k, line - (onLine ? 1 : 0));
      const bool second = vertical ? g.isBlocked(line, k) : g.isBlocked(k, line);
      if (onLine ? (first && second) : second) return false;
    }
    return true;
  };
  if (std::abs(dx) < kEps) return alongLine(ax, std::min(ay, by), std::max(ay, by), true);
  if (std::abs(dy) < kEps) return alongLine(ay, std::min(ax, bx), std::max(ax, bx), false);
  const double xmin = std::min(ax, bx), xmax = std::max(ax, bx);
  const double slope = dy / dx;
  const int i0 = static_cast<int>(std::floor(xmin + kEps)), i1 = static_cast<int>(std::ceil(xmax - kEps));
  for (int i = i0; i < i1; ++i) {
    // The part of the segment inside column i, shrunk by kEps at the column's sides.
    const double xa = std::max(xmin, i + kEps), xb = std::min(xmax, i + 1 - kEps);
    if (xa >= xb) continue;
    const double ya = ay + (xa - ax) * slope, yb = ay + (xb - ax) * slope;
    const double lo = std::min(ya, yb), hi = std::max(ya, yb);
    const int j0 = static_cast<int>(std::floor(lo + kEps)), j1 = static_cast<int>(std::ceil(hi - kEps));
    for (int j = j0; j < j1; ++j) {
      work += 1;
      if (g.isBlocked(i, j)) return false;
    }
  }
  return true;
}

PathResult shortestPath(const Grid& g, double sx, double sy, double tx, double ty, std::size_t maxCorners,
                        double maxWork) {
  PathResult out;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (lineOfSight(g, sx, sy, tx, ty, out.work)) {
    out.length = std::hypot(tx - sx, ty - sy);
    return out;
  }
  // Convex corners: a grid vertex with exactly one blocked cell, or two diagonally opposite.
  std::vector<double> cx, cy;
  std::vector<Tangent> type;
  for (int j = 0; j <= g.ny; ++j) {
    for (int i = 0; i <= g.nx; ++i) {
      const bool sw = g.isBlocked(i - 1, j - 1), se = g.isBlocked(i, j - 1);
      const bool nw = g.isBlocked(i - 1, j), ne = g.isBlocked(i, j);
      const int n = sw + se + nw + ne;
      Tangent t;
      if (n == 1) {
        t = (ne || sw) ? Tangent::kNeSw : Tangent::kNwSe;
      } else if (n == 2 && ne == sw) {
        t = ne ? Tangent::kNeSw : Tangent::kNwSe;
      } else {
        continue;
      }
      cx.push_back(i);
      cy.push_back(j);
      type.push_back(t);
      if (cx.size() > maxCorners) {
        out.corners = cx.size();
        out.tooManyCorners = true;
        return out;
      }
    }
  }
  out.corners = cx.size();
  const std::size_t n = cx.size();
  // Node n is the start; corners are 0..n-1.
  std::vector<double> cost(n + 1, kInf);
  std::vector<std::uint8_t> closed(n + 1, 0);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  cost[n] = 0;
  open.push({std::hypot(tx - sx, ty - sy), n});
  double best = kInf;
  while (!open.empty()) {
    const auto [f, u] = open.top();
    open.pop();
    if (closed[u]) continue;
    if (f >= best) break;
    closed[u] = 1;
    ++out.expansions;
    const double px = u == n ? sx : cx[u], py = u == n ? sy : cy[u];
    const double gu = cost[u];
    {
      const double dx = tx - px, dy = ty - py;
      const double total = gu + std::hypot(dx, dy);
      if (total < best && (u == n || tangent(type[u], dx, dy)) && lineOfSight(g, px, py, tx, ty, out.work))
        best = total;
    }
    for (std::size_t v = 0; v < n; ++v) {
      if (closed[v]) continue;
      const double dx = cx[v] - px, dy = cy[v] - py;
      if (!tangent(type[v], dx, dy) || (u != n && !tangent(type[u], dx, dy))) continue;
      const double nd = gu + std::hypot(dx, dy);
      if (nd >= cost[v]) continue;
      const double h = std::hypot(tx - cx[v], ty - cy[v]);
      if (nd + h >= best) continue;
      if (!lineOfSight(g, px, py, cx[v], cy[v], out.work)) continue;
      cost[v] = nd;
      open.push({nd + h, v});
    }
    if (out.work > maxWork) {
      out.overBudget = true;
      return out;
    }
  }
  out.length = best;
  return out;
}

}  // namespace voxbench::bounds
