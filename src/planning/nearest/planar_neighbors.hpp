#pragma once
// PlanarNeighbors: an ompl::NearestNeighbors for states of the SE2 family (SE2, Dubins,
// Reeds-Shepp) that answers as OMPL's linear search does while computing few distances.
//
// Index:
//   NearestRule          - what nearest() answers: Linear's exact nearest, or SqrtApprox's sample.
//   PlanarNeighbors<T>   - the structure; T is a planner's element (Motion*, shared_ptr<Vertex>).
//   PlanarNeighborsExact, PlanarNeighborsSqrtApprox - one-parameter aliases for a planner's
//                          setNearestNeighbors<NN>().
//
// The pruning rests on one promise of the distance function: it is at least the Euclidean
// distance between the two states' (x, y) positions. Dubins and Reeds-Shepp lengths are (a curve
// is never shorter than the chord); OMPL's SE2 distance is that distance (weight 1) plus a
// non-negative yaw term. Positions sit in a uniform grid; a query visits cells in rings of
// increasing distance and computes the true distance (element first, query second, as
// NearestNeighborsLinear does) only where the Euclidean bound can still beat the answer so far.
//
// Answers, ties included, are those of NearestNeighborsLinear (nearestK, nearestR, and nearest()
// under NearestRule::Exact) or NearestNeighborsSqrtApprox (nearest() under SqrtApprox):
// - nearest(): the first element in insertion order among those at the least distance.
// - nearestR(): the elements within the radius in insertion order, then std::sort by distance:
//   the sequence and the comparisons Linear's sort sees, so the same order among equal distances.
// - nearestK(): the k + 1 least (distance, insertion) pairs; when their distances are all
//   distinct that is Linear's answer. Otherwise (equal distances, NaN) the order among equals is
//   whatever std::partial_sort makes of Linear's sequence, so the query runs that partial_sort on
//   the insertion-ordered elements, with a comparator that gives Linear's outcomes but skips a
//   distance whose Euclidean bound already decides the comparison.
//
// Not thread-safe: queries reuse scratch buffers (as GNATNoThreadSafety does); one planner thread.
// Elements must not move (their state's x and y are read when added and assumed constant).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <ompl/base/State.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/Exception.h>

namespace voxbench::planning {

/// What nearest() answers. Exact: NearestNeighborsLinear's nearest (what GNAT gives in a metric
/// space). SqrtApprox: NearestNeighborsSqrtApprox's, the best of its 1 + floor(sqrt(n)) sampled
/// elements (what OMPL's SelfConfig installs for Dubins and Reeds-Shepp).
enum class NearestRule { Exact, SqrtApprox };

namespace detail {

/// The OMPL state of a planner element, the one its planner's distance function reads: RRT*'s
/// Motion::state, SST's and LBT-RRT's Motion::state_ (an SST witness's getState() is another's),
/// FMT*'s getState().
template <typename T>
const ompl::base::State* stateOf(const T& e) {
  if constexpr (requires { e->state; }) {
    return e->state;
  } else if constexpr (requires { e->state_; }) {
    return e->state_;
  } else {
    return e->getState();
  }
}

}  // namespace detail

template <typename T, NearestRule kRule>
class PlanarNeighbors : public ompl::NearestNeighbors<T> {
 public:
  PlanarNeighbors() = default;

  [[nodiscard]] bool reportsSortedResults() const override { return true; }

  void clear() override {
    items_.clear();
    cells_.clear();
    odd_.clear();
    nx_ = ny_ = 0;
    builtFor_ = 0;
    next_ = 0;
    checks_ = 0;
    offset_ = 0;
  }

  void add(const T& data) override {
    insert(data);
    updateCheckCount();
  }

  void add(const std::vector<T>& data) override {
    items_.reserve(items_.size() + data.size());
    for (const T& d : data) insert(d);
    updateCheckCount();
  }

  /// Removes the last-added occurrence of `data` (as Linear does).
  bool remove(const T& data) override {
    for (std::size_t i = items_.size(); i-- > 0;) {
      if (!(items_[i].elem == data)) continue;
      const Item it = items_[i];
      items_.erase(items_.begin() + static_cast<std::ptrdiff_t>(i));
      std::vector<Item>& home = placed(it) ? cells_[cellIndex(it.x, it.y)] : odd_;
      for (std::size_t j = 0; j < home.size(); ++j) {
        if (home[j].seq == it.seq) {
          home[j] = home.back();
          home.pop_back();
          break;
        }
      }
      updateCheckCount();
      return true;
    }
    return false;
  }

  T nearest(const T& data) const override {
    if (items_.empty()) throw ompl::Exception("No elements found in nearest neighbors data structure");
    const Point q = pointOf(data);
    if constexpr (kRule == NearestRule::SqrtApprox) {
      return sampledNearest(data, q);
    } else {
      return exactNearest(data, q);
    }
  }

  void nearestK(const T& data, std::size_t k, std::vector<T>& nbh) const override {
    nbh.clear();
    if (k == 0 || items_.empty()) return;
    const Point q = pointOf(data);
    const std::size_t want = std::min(k + 1, items_.size());
    // A max-heap of the `want` least (distance, insertion) pairs found so far.
    std::vector<Found>& heap = found_;
    heap.clear();
    bool unsure = false;
    const auto bound = [&] {
      return heap.size() < want ? std::numeric_limits<double>::infinity() : heap.front().d;
    };
    visit(q, bound, [&](const Item& it) {
      const double d = distance(it, data);
      if (std::isnan(d)) unsure = true;
      const Found f{d, it.seq, it.elem};
      if (heap.size() < want) {
        heap.push_back(f);
        std::push_heap(heap.begin(), heap.end(), before);
      } else if (before(f, heap.front())) {
        std::pop_heap(heap.begin(), heap.end(), before);
        heap.back() = f;
        std::push_heap(heap.begin(), heap.end(), before);
      }
    });
    std::sort_heap(heap.begin(), heap.end(), before);
    for (std::size_t i = 1; i < heap.size() && !unsure; ++i) unsure = !(heap[i - 1].d < heap[i].d);
    if (unsure) {
      linearK(data, q, k, nbh);
      return;
    }
    const std::size_t n = std::min(k, heap.size());
    nbh.reserve(n);
    for (std::size_t i = 0; i < n; ++i) nbh.push_back(heap[i].elem);
  }

  void nearestR(const T& data, double radius, std::vector<T>& nbh) const override {
    nbh.clear();
    if (items_.empty()) return;
    const Point q = pointOf(data);
    std::vector<Found>& in = found_;
    in.clear();
    visit(
        q, [radius] { return radius; },
        [&](const Item& it) {
          const double d = distance(it, data);
          if (d <= radius) in.push_back({d, it.seq, it.elem});
        });
    std::sort(in.begin(), in.end(), [](const Found& a, const Found& b) { return a.seq < b.seq; });
    std::sort(in.begin(), in.end(), [](const Found& a, const Found& b) { return a.d < b.d; });
    nbh.reserve(in.size());
    for (const Found& f : in) nbh.push_back(f.elem);
  }

  [[nodiscard]] std::size_t size() const override { return items_.size(); }

  /// The elements in insertion order (as Linear lists them).
  void list(std::vector<T>& data) const override {
    data.clear();
    data.reserve(items_.size());
    for (const Item& it : items_) data.push_back(it.elem);
  }

  /// Distances computed by queries since construction (for tests and benchmarks).
  [[nodiscard]] std::uint64_t distanceCalls() const noexcept { return distanceCalls_; }

 private:
  struct Point {
    double x, y;
  };
  struct Item {
    T elem;
    double x, y;
    std::uint64_t seq;  // insertion order
  };
  struct Found {
    double d;
    std::uint64_t seq;
    T elem;
  };
  static bool before(const Found& a, const Found& b) { return a.d < b.d || (a.d == b.d && a.seq < b.seq); }

  // Far above the rounding of a curve's length (~1e-15 relative), far below any distance that matters.
  static constexpr double kShrink = 1.0 - 1e-9;
  static constexpr std::size_t kPerCell = 2;  // elements per cell the grid is sized for

  static Point pointOf(const T& e) {
    const auto* s = detail::stateOf(e)->template as<ompl::base::SE2StateSpace::StateType>();
    return {s->getX(), s->getY()};
  }

  // A lower bound on distance(it, query) (which is at least the Euclidean distance).
  static double bound(const Item& it, const Point& q) {
    const double dx = it.x - q.x, dy = it.y - q.y;
    return std::sqrt(dx * dx + dy * dy) * kShrink;
  }

  double distance(const Item& it, const T& query) const {
    ++distanceCalls_;
    return this->distFun_(it.elem, query);
  }

  static bool finite(double x, double y) { return std::isfinite(x) && std::isfinite(y); }
  bool placed(const Item& it) const {
    return finite(it.x, it.y) && nx_ > 0 && it.x >= x0_ && it.y >= y0_ && it.x < x1_ && it.y < y1_;
  }
  // A cell coordinate, possibly outside the grid (clamped far out, so that the cast is defined).
  static long cellOf(double v) { return static_cast<long>(std::clamp(std::floor(v), -1e12, 1e12)); }
  long cellX(double x) const { return cellOf((x - x0_) / h_); }
  long cellY(double y) const { return cellOf((y - y0_) / h_); }
  std::size_t cellIndex(double x, double y) const {
    const long cx = std::clamp(cellX(x), 0L, nx_ - 1), cy = std::clamp(cellY(y), 0L, ny_ - 1);
    return static_cast<std::size_t>(cy * nx_ + cx);
  }

  void insert(const T& data) {
    const Point p = pointOf(data);
    const Item it{data, p.x, p.y, next_++};
    items_.push_back(it);
    if (!finite(p.x, p.y)) {
      odd_.push_back(it);  // no position to bound by: every query computes its distance
      return;
    }
    if (nx_ == 0 || items_.size() > 2 * builtFor_ || !placed(it)) {
      rebuild();
      return;
    }
    cells_[cellIndex(p.x, p.y)].push_back(it);
  }

  // Sizes the grid to the elements' bounding box (a quarter wider each way, so a growing tree
  // rebuilds rarely) with about kPerCell elements a cell.
  void rebuild() {
    double lx = std::numeric_limits<double>::infinity(), ly = lx, hx = -lx, hy = -lx;
    std::size_t n = 0;
    for (const Item& it : items_) {
      if (!finite(it.x, it.y)) continue;
      lx = std::min(lx, it.x);
      ly = std::min(ly, it.y);
      hx = std::max(hx, it.x);
      hy = std::max(hy, it.y);
      ++n;
    }
    cells_.clear();
    odd_.clear();
    for (const Item& it : items_) {
      if (!finite(it.x, it.y)) odd_.push_back(it);
    }
    builtFor_ = n;
    if (n == 0) {
      nx_ = ny_ = 0;
      return;
    }
    const double w = std::max(hx - lx, 1e-3), hgt = std::max(hy - ly, 1e-3);
    x0_ = lx - 0.25 * w;
    y0_ = ly - 0.25 * hgt;
    x1_ = hx + 0.25 * w;
    y1_ = hy + 0.25 * hgt;
    const double cells = static_cast<double>(std::max<std::size_t>(1, n / kPerCell));
    h_ = std::sqrt((x1_ - x0_) * (y1_ - y0_) / cells);
    nx_ = std::max(1L, static_cast<long>(std::ceil((x1_ - x0_) / h_)));
    ny_ = std::max(1L, static_cast<long>(std::ceil((y1_ - y0_) / h_)));
    x1_ = x0_ + static_cast<double>(nx_) * h_;  // the cells cover the box exactly
    y1_ = y0_ + static_cast<double>(ny_) * h_;
    cells_.assign(static_cast<std::size_t>(nx_ * ny_), {});
    for (const Item& it : items_) {
      if (finite(it.x, it.y)) cells_[cellIndex(it.x, it.y)].push_back(it);
    }
  }

  // Calls `take` for every element whose Euclidean bound does not exceed limit() (re-read as the
  // answer improves), rings of cells nearest first; elements without a position always.
  template <typename Limit, typename Take>
  void visit(const Point& q, const Limit& limit, const Take& take) const {
    for (const Item& it : odd_) take(it);
    if (nx_ == 0) return;
    if (!finite(q.x, q.y)) {  // nothing bounds a distance from q
      for (const auto& c : cells_) {
        for (const Item& it : c) take(it);
      }
      return;
    }
    const long qx = cellX(q.x), qy = cellY(q.y);
    // Distance from q to the edges of its own (possibly virtual) cell: ring r's cells are at
    // least (r - 1) * h + edge away.
    const double fx = q.x - (x0_ + static_cast<double>(qx) * h_);
    const double fy = q.y - (y0_ + static_cast<double>(qy) * h_);
    const double edge = std::max(0.0, std::min({fx, h_ - fx, fy, h_ - fy}));
    const auto cell = [&](long cx, long cy) {
      // The cell's rectangle bounds its elements' distances.
      const double rx = x0_ + static_cast<double>(cx) * h_, ry = y0_ + static_cast<double>(cy) * h_;
      const double dx = std::max({rx - q.x, 0.0, q.x - rx - h_});
      const double dy = std::max({ry - q.y, 0.0, q.y - ry - h_});
      if (std::sqrt(dx * dx + dy * dy) * kShrink > limit()) return;
      for (const Item& it : cells_[static_cast<std::size_t>(cy * nx_ + cx)]) {
        if (bound(it, q) <= limit()) take(it);
      }
    };
    // Rings before `first` miss the grid; rings after `last` lie beyond it.
    const long first = std::max({0L, -qx, qx - (nx_ - 1), -qy, qy - (ny_ - 1)});
    const long last = std::max({qx, nx_ - 1 - qx, qy, ny_ - 1 - qy});
    for (long r = first; r <= last; ++r) {
      if (r > 0 && ((static_cast<double>(r) - 1.0) * h_ + edge) * kShrink > limit()) break;
      if (r == 0) {
        cell(qx, qy);
        continue;
      }
      const long xa = std::max(qx - r, 0L), xb = std::min(qx + r, nx_ - 1);
      const long ya = std::max(qy - r + 1, 0L), yb = std::min(qy + r - 1, ny_ - 1);
      for (const long cy : {qy - r, qy + r}) {
        if (cy < 0 || cy >= ny_) continue;
        for (long cx = xa; cx <= xb; ++cx) cell(cx, cy);
      }
      for (const long cx : {qx - r, qx + r}) {
        if (cx < 0 || cx >= nx_) continue;
        for (long cy = ya; cy <= yb; ++cy) cell(cx, cy);
      }
    }
  }

  T exactNearest(const T& data, const Point& q) const {
    double best = std::numeric_limits<double>::infinity();
    std::uint64_t bestSeq = std::numeric_limits<std::uint64_t>::max();
    const Item* pick = nullptr;
    bool nan = false;
    visit(
        q, [&best] { return best; },
        [&](const Item& it) {
          const double d = distance(it, data);
          if (std::isnan(d)) nan = true;
          if (d < best || (d == best && it.seq < bestSeq)) {
            best = d;
            bestSeq = it.seq;
            pick = &it;
          }
        });
    if (nan || pick == nullptr) {  // Linear's scan, NaN comparisons and all
      std::size_t pos = items_.size();
      double dmin = 0.0;
      for (std::size_t i = 0; i < items_.size(); ++i) {
        const double d = distance(items_[i], data);
        if (pos == items_.size() || dmin > d) {
          pos = i;
          dmin = d;
        }
      }
      return items_[pos].elem;
    }
    return pick->elem;
  }

  // SqrtApprox's sample (1 + floor(sqrt(n)) elements, by position in insertion order, from a
  // rotating offset), skipping an element whose bound shows it cannot beat the best so far.
  T sampledNearest(const T& data, const Point& q) const {
    const std::size_t n = items_.size();
    std::size_t pos = n;
    double dmin = 0.0;
    for (std::size_t j = 0; j < checks_; ++j) {
      const std::size_t i = (j * checks_ + offset_) % n;
      if (pos != n && bound(items_[i], q) >= dmin) continue;
      const double d = distance(items_[i], data);
      if (pos == n || dmin > d) {
        pos = i;
        dmin = d;
      }
    }
    offset_ = (offset_ + 1) % checks_;
    return items_[pos].elem;
  }

  // std::partial_sort (std::sort when k >= n) over the elements in insertion order: Linear's
  // nearestK. A distance is computed when a comparison needs it and its bound cannot decide it.
  void linearK(const T& data, const Point& q, std::size_t k, std::vector<T>& nbh) const {
    const std::size_t n = items_.size();
    std::vector<double>& d = lazy_;
    d.assign(n, std::numeric_limits<double>::quiet_NaN());
    std::vector<char>& known = known_;
    known.assign(n, 0);
    std::vector<std::size_t>& order = order_;
    order.resize(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    const auto get = [&](std::size_t i) {
      if (!known[i]) {
        d[i] = distance(items_[i], data);
        known[i] = 1;
      }
      return d[i];
    };
    // Linear's comparator: distance(a) < distance(b).
    const auto less = [&](std::size_t a, std::size_t b) {
      const double db = get(b);
      if (!known[a] && bound(items_[a], q) >= db) return false;
      return get(a) < db;
    };
    if (n > k) {
      std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k), order.end(), less);
      order.resize(k);
    } else {
      std::sort(order.begin(), order.end(), less);
    }
    nbh.reserve(order.size());
    for (std::size_t i : order) nbh.push_back(items_[i].elem);
  }

  void updateCheckCount() {
    checks_ = 1 + static_cast<std::size_t>(std::floor(std::sqrt(static_cast<double>(items_.size()))));
  }

  std::vector<Item> items_;               // insertion order
  std::vector<std::vector<Item>> cells_;  // row-major, nx_ * ny_
  std::vector<Item> odd_;                 // elements without a finite position
  double x0_ = 0.0, y0_ = 0.0, x1_ = 0.0, y1_ = 0.0, h_ = 1.0;
  long nx_ = 0, ny_ = 0;
  std::size_t builtFor_ = 0;
  std::uint64_t next_ = 0;
  std::size_t checks_ = 0;
  mutable std::size_t offset_ = 0;
  mutable std::uint64_t distanceCalls_ = 0;
  mutable std::vector<Found> found_;
  mutable std::vector<double> lazy_;
  mutable std::vector<char> known_;
  mutable std::vector<std::size_t> order_;
};

/// One-parameter forms for a planner's setNearestNeighbors<NN>().
template <typename T>
using PlanarNeighborsExact = PlanarNeighbors<T, NearestRule::Exact>;
template <typename T>
using PlanarNeighborsSqrtApprox = PlanarNeighbors<T, NearestRule::SqrtApprox>;

}  // namespace voxbench::planning
