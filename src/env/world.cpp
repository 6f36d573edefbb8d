#include "voxbench/env/world.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "voxbench/core/seed.hpp"

namespace voxbench::env {
namespace {

using core::Aabb;
using core::Error;

constexpr double kHectare = 10000.0;
constexpr int kTile = 64;  // columns per tile side: a key-aligned block, so leaves go in key order

// A seeded stream of doubles in [0, 1) (SplitMix64), the same on every platform.
class Stream {
 public:
  explicit Stream(std::uint64_t seed) : state_(seed) {}
  double uniform() noexcept { return static_cast<double>(core::mix64(state_++) >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  bool coin() noexcept { return uniform() < 0.5; }

 private:
  std::uint64_t state_;
};

// Value noise: a hashed lattice value in [-1, 1] at each integer point, blended with a quintic.
double lattice(std::uint64_t seed, std::int64_t ix, std::int64_t iy) noexcept {
  const std::uint64_t h =
      core::mix64(seed ^ core::mix64(static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ull ^
                                     static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4Full));
  return static_cast<double>(h >> 11) * 0x1.0p-52 - 1.0;
}

double fade(double t) noexcept {
  return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

double valueNoise(std::uint64_t seed, double x, double y) noexcept {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double u = fade(x - fx), v = fade(y - fy);
  const double a = lattice(seed, ix, iy), b = lattice(seed, ix + 1, iy);
  const double c = lattice(seed, ix, iy + 1), d = lattice(seed, ix + 1, iy + 1);
  return (a + (b - a) * u) * (1.0 - v) + (c + (d - c) * u) * v;
}

// One primitive, occupying a z interval in each column of its footprint.
struct Primitive {
  enum class Shape { Box, Cylinder, Sphere } shape = Shape::Box;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // xy footprint
  double z0 = 0, z1 = 0;                  // Box, Cylinder: z range (z0 ignored when grounded)
  double cx = 0, cy = 0, cz = 0, r = 0;   // Cylinder: axis (cx, cy), radius r; Sphere: centre, radius
  bool grounded = false;                  // starts on the ground in each column
};

// A raised platform of `height` with a ramp of `rampLength` at each end, along x or along y.
struct Ramp {
  double cx = 0, cy = 0, length = 0, width = 0, height = 0, rampLength = 0;
  bool alongY = false;
  [[nodiscard]] double lift(double x, double y) const noexcept {
    double u = x - cx, v = y - cy;
    if (alongY) std::swap(u, v);
    if (std::abs(v) > width / 2 || std::abs(u) > length / 2) return 0.0;
    return height * std::clamp((length / 2 - std::abs(u)) / rampLength, 0.0, 1.0);
  }
};

// Everything placed in a world, before any cell is set.
struct Layout {
  std::vector<Ramp> ramps;
  std::vector<WorldObject> objects;
  std::vector<Primitive> primitives;
  double volume = 0.0;  // m^3 of the primitives, for the estimate
};

class Ground {
 public:
  Ground(const WorldSpec& spec, const std::vector<Ramp>& ramps)
      : seed_(core::deriveSeed(spec.seed, {core::hashName("ground")})),
        amplitude_(spec.hillAmplitude),
        wavelength_(spec.hillWavelength),
        ramps_(ramps) {}

  [[nodiscard]] double noise(double x, double y) const noexcept {
    if (amplitude_ <= 0.0) return 0.0;
    double sum = 0.0, amp = 1.0, norm = 0.0, wl = wavelength_;
    for (int octave = 0; octave < 4; ++octave) {
      sum += amp * valueNoise(seed_ + static_cast<std::uint64_t>(octave), x / wl, y / wl);
      norm += amp;
      amp *= 0.5;
      wl *= 0.5;
    }
    return amplitude_ * sum / norm;
  }

  [[nodiscard]] double height(double x, double y) const noexcept {
    double lift = 0.0;
    for (const Ramp& r : ramps_) lift = std::max(lift, r.lift(x, y));
    return noise(x, y) + lift;
  }

  [[nodiscard]] double height(double x, double y, const std::vector<const Ramp*>& ramps) const noexcept {
    double lift = 0.0;
    for (const Ramp* r : ramps) lift = std::max(lift, r->lift(x, y));
    return noise(x, y) + lift;
  }

 private:
  std::uint64_t seed_;
  double amplitude_, wavelength_;
  const std::vector<Ramp>& ramps_;
};

bool overlaps(const Aabb& a, const Aabb& b, double margin) noexcept {
  return a.min.x - margin < b.max.x && b.min.x - margin < a.max.x && a.min.y - margin < b.max.y &&
         b.min.y - margin < a.max.y;
}

// Places objects of one kind: `make(stream, x, y)` builds one at a candidate centre and returns
// its footprint; footprints keep 2 m from each other and 1 m from the world's edge.
class Placer {
 public:
  Placer(const WorldSpec& spec, Layout& layout) : spec_(spec), layout_(layout) {}

  template <typename Make>
  void place(WorldObjectKind kind, double density, Make make) {
    const double areaHa = spec_.sizeX * spec_.sizeY / kHectare;
    const auto count = static_cast<long long>(std::llround(density * areaHa));
    Stream s(core::deriveSeed(spec_.seed, {core::hashName(kindName(kind).data())}));
    for (long long n = 0; n < count; ++n) {
      for (int attempt = 0; attempt < 50; ++attempt) {
        const double x = s.uniform(-spec_.sizeX / 2, spec_.sizeX / 2);
        const double y = s.uniform(-spec_.sizeY / 2, spec_.sizeY / 2);
        const std::size_t mark = layout_.primitives.size();
        const std::size_t rampMark = layout_.ramps.size();
        const double volumeMark = layout_.volume;
        const Aabb box = make(s, x, y);
        if (fits(box)) {
          layout_.objects.push_back({kind, box});
          break;
        }
        layout_.primitives.resize(mark);
        layout_.ramps.resize(rampMark);
        layout_.volume = volumeMark;
      }
    }
  }

 private:
  [[nodiscard]] bool fits(const Aabb& box) const {
    if (box.min.x < -spec_.sizeX / 2 + 1 || box.max.x > spec_.sizeX / 2 - 1 ||
        box.min.y < -spec_.sizeY / 2 + 1 || box.max.y > spec_.sizeY / 2 - 1)
      return false;
    return std::none_of(layout_.objects.begin(), layout_.objects.end(),
                        [&](const WorldObject& o) { return overlaps(o.bounds, box, 2.0); });
  }

  const WorldSpec& spec_;
  Layout& layout_;
};

void addBox(Layout& l, double x0, double y0, double x1, double y1, double z0, double z1, bool grounded) {
  Primitive p;
  p.shape = Primitive::Shape::Box;
  p.x0 = x0, p.y0 = y0, p.x1 = x1, p.y1 = y1, p.z0 = z0, p.z1 = z1, p.grounded = grounded;
  l.primitives.push_back(p);
  l.volume += (x1 - x0) * (y1 - y0) * (z1 - z0);
}

void addCylinder(Layout& l, double cx, double cy, double r, double z1, double base) {
  Primitive p;
  p.shape = Primitive::Shape::Cylinder;
  p.cx = cx, p.cy = cy, p.r = r, p.x0 = cx - r, p.y0 = cy - r, p.x1 = cx + r, p.y1 = cy + r, p.z1 = z1;
  p.grounded = true;
  l.primitives.push_back(p);
  l.volume += M_PI * r * r * (z1 - base);
}

void addSphere(Layout& l, double cx, double cy, double cz, double r) {
  Primitive p;
  p.shape = Primitive::Shape::Sphere;
  p.cx = cx, p.cy = cy, p.cz = cz, p.r = r, p.x0 = cx - r, p.y0 = cy - r, p.x1 = cx + r, p.y1 = cy + r;
  p.z0 = cz - r, p.z1 = cz + r;
  l.primitives.push_back(p);
  l.volume += 4.0 / 3.0 * M_PI * r * r * r;
}

Layout makeLayout(const WorldSpec& spec) {
  Layout l;
  Placer placer(spec, l);
  const Ground ground(spec, l.ramps);

  // Ramps first: they raise the ground the other objects stand on.
  placer.place(WorldObjectKind::Ramp, spec.density.ramps, [&](Stream& s, double x, double y) {
    Ramp r;
    r.cx = x, r.cy = y;
    r.alongY = s.coin();
    r.height = s.uniform(0.8, 1.6);
    r.rampLength = r.height / std::tan(s.uniform(8.0, 16.0) * M_PI / 180.0);
    r.length = 2 * r.rampLength + s.uniform(4.0, 12.0);
    r.width = s.uniform(3.0, 6.0);
    l.ramps.push_back(r);
    const double hx = (r.alongY ? r.width : r.length) / 2, hy = (r.alongY ? r.length : r.width) / 2;
    const double base = ground.noise(x, y);
    return Aabb{{x - hx, y - hy, base - spec.hillAmplitude}, {x + hx, y + hy, base + r.height}};
  });

  placer.place(WorldObjectKind::House, spec.density.houses, [&](Stream& s, double x, double y) {
    const double hx = s.uniform(3.0, 6.0), hy = s.uniform(3.0, 6.0), h = s.uniform(3.0, 5.0);
    const double t = 0.3, door = 1.4;
    const double base = ground.height(x, y), top = base + h;
    const double x0 = x - hx, x1 = x + hx, y0 = y - hy, y1 = y + hy;
    // Walls, with a door in the south wall, and a flat roof.
    addBox(l, x0, y0, x - door / 2, y0 + t, 0, top, true);
    addBox(l, x + door / 2, y0, x1, y0 + t, 0, top, true);
    addBox(l, x0, y1 - t, x1, y1, 0, top, true);
    addBox(l, x0, y0, x0 + t, y1, 0, top, true);
    addBox(l, x1 - t, y0, x1, y1, 0, top, true);
    addBox(l, x0, y0, x1, y1, top - t, top, false);
    return Aabb{{x0, y0, base}, {x1, y1, top}};
  });

  placer.place(WorldObjectKind::PlantRows, spec.density.plants, [&](Stream& s, double x, double y) {
    const double length = s.uniform(10.0, 20.0), spacing = 1.5, step = 0.6;
    const int rows = static_cast<int>(s.uniform(4.0, 9.0));
    const double x0 = x - length / 2, y0 = y - (rows - 1) * spacing / 2;
    double zmin = 1e300, zmax = -1e300;
    for (int row = 0; row < rows; ++row) {
      for (double px = x0; px <= x0 + length; px += step) {
        const double py = y0 + row * spacing, r = s.uniform(0.25, 0.4);
        const double g = ground.height(px, py);
        addSphere(l, px, py, g + 0.8 * r, r);
        zmin = std::min(zmin, g), zmax = std::max(zmax, g + 1.8 * r);
      }
    }
    return Aabb{{x0 - 0.4, y0 - 0.4, zmin}, {x0 + length + 0.4, y0 + (rows - 1) * spacing + 0.4, zmax}};
  });

  placer.place(WorldObjectKind::Tree, spec.density.trees, [&](Stream& s, double x, double y) {
    const double trunkR = s.uniform(0.15, 0.3), trunkH = s.uniform(2.0, 3.5), crownR = s.uniform(1.2, 2.5);
    const double base = ground.height(x, y), cz = base + trunkH + 0.8 * crownR;
    addCylinder(l, x, y, trunkR, base + trunkH + 0.5 * crownR, base);
    addSphere(l, x, y, cz, crownR);
    return Aabb{{x - crownR, y - crownR, base}, {x + crownR, y + crownR, cz + crownR}};
  });

  placer.place(WorldObjectKind::LampPost, spec.density.lamps, [&](Stream& s, double x, double y) {
    const double h = s.uniform(4.0, 6.0), pole = 0.1;
    const double base = ground.height(x, y);
    addBox(l, x - pole, y - pole, x + pole, y + pole, 0, base + h, true);
    addBox(l, x - pole, y - 0.15, x + 0.8, y + 0.15, base + h - 0.3, base + h, false);
    return Aabb{{x - pole, y - 0.15, base}, {x + 0.8, y + 0.15, base + h}};
  });
  return l;
}

// The z interval primitive `p` occupies in the column centred at (x, y); false when none.
bool span(const Primitive& p, double x, double y, double& z0, double& z1) noexcept {
  switch (p.shape) {
    case Primitive::Shape::Box:
      if (x < p.x0 || x >= p.x1 || y < p.y0 || y >= p.y1) return false;
      z0 = p.z0, z1 = p.z1;
      return true;
    case Primitive::Shape::Cylinder: {
      const double d2 = (x - p.cx) * (x - p.cx) + (y - p.cy) * (y - p.cy);
      if (d2 > p.r * p.r) return false;
      z0 = p.z0, z1 = p.z1;
      return true;
    }
    case Primitive::Shape::Sphere: {
      const double d2 = (x - p.cx) * (x - p.cx) + (y - p.cy) * (y - p.cy);
      if (d2 > p.r * p.r) return false;
      const double h = std::sqrt(p.r * p.r - d2);
      z0 = p.cz - h, z1 = p.cz + h;
      return true;
    }
  }
  return false;
}

Error specError(const std::string& what) {
  return Error{"world: " + what};
}

core::Result<void> validate(const WorldSpec& spec) {
  if (!(spec.sizeX > 0) || !(spec.sizeY > 0))
    return specError("--size must be two positive numbers of metres");
  if (!(spec.resolution > 0)) return specError("--resolution must be a positive number of metres");
  const double half = 32768.0 * spec.resolution;  // OctoMap's 16-bit keys, either side of the origin
  if (spec.sizeX / 2 + spec.hillAmplitude >= half || spec.sizeY / 2 >= half) {
    std::ostringstream m;
    m << "a world of " << spec.sizeX << " x " << spec.sizeY << " m does not fit OctoMap's 65536 cells at "
      << spec.resolution << " m (at most " << 2 * half << " m a side)";
    return specError(m.str());
  }
  const auto& d = spec.density;
  for (double v : {d.houses, d.lamps, d.plants, d.trees, d.ramps}) {
    if (!(v >= 0)) return specError("densities must be zero or more objects per hectare");
  }
  if (!(spec.hillAmplitude >= 0)) return specError("--hills must be zero or more metres");
  if (!(spec.hillWavelength > 0)) return specError("the hills' wavelength must be positive");
  return {};
}

}  // namespace

std::string_view kindName(WorldObjectKind kind) noexcept {
  switch (kind) {
    case WorldObjectKind::Ramp:
      return "ramp";
    case WorldObjectKind::House:
      return "house";
    case WorldObjectKind::LampPost:
      return "lamp_post";
    case WorldObjectKind::PlantRows:
      return "plant_rows";
    case WorldObjectKind::Tree:
      return "tree";
  }
  return "?";
}

WorldEstimate estimateWorld(const WorldSpec& spec) {
  WorldEstimate e;
  const double res = spec.resolution;
  const auto nx = static_cast<std::size_t>(std::ceil(spec.sizeX / res));
  const auto ny = static_cast<std::size_t>(std::ceil(spec.sizeY / res));
  e.columns = nx * ny;
  // Each column holds its top cell and fills down to its lowest neighbour: about half the
  // ground's gradient in cells on average (the noise's octaves each add to it).
  const double gradient = spec.hillAmplitude * 2.0 * M_PI / spec.hillWavelength * 2.0;
  const double ground = static_cast<double>(e.columns) * (1.05 + 0.5 * gradient);
  const double areaHa = spec.sizeX * spec.sizeY / kHectare;
  // Each kind's mean solid volume (m^3; a ramp: the area of its side walls, m^2), with a quarter
  // to spare.
  const auto& d = spec.density;
  const double volume = d.houses * (36 * 4 * 0.3 + 81 * 0.3) + d.lamps * (0.04 * 5 + 0.07) +
                        d.plants * (6.5 * 26 * 4.0 / 3.0 * M_PI * 0.036) +
                        d.trees * (4.0 / 3.0 * M_PI * 7.1 + 0.3);
  const double walls = d.ramps * 30.0;
  const double objects = 1.25 * areaHa * (volume / (res * res * res) + walls / (res * res));
  e.occupiedCells = static_cast<std::size_t>(ground + objects);
  e.treeBytes = static_cast<std::size_t>(static_cast<double>(e.occupiedCells) * kBytesPerOccupiedLeaf);
  return e;
}

core::Result<World> generateWorld(const WorldSpec& spec) {
  if (auto ok = validate(spec); !ok) return ok.error();
  const Layout layout = makeLayout(spec);
  const Ground ground(spec, layout.ramps);

  World world;
  world.objects = layout.objects;
  world.tree = std::make_shared<octomap::OcTree>(spec.resolution);
  octomap::OcTree& tree = *world.tree;
  const float occupied = tree.getClampingThresMaxLog();
  const double res = spec.resolution;

  // Columns by index: column i spans [i res, (i + 1) res), as OctoMap's keys do.
  const auto i0 = static_cast<long>(std::floor(-spec.sizeX / 2 / res));
  const auto i1 = static_cast<long>(std::ceil(spec.sizeX / 2 / res));  // exclusive
  const auto j0 = static_cast<long>(std::floor(-spec.sizeY / 2 / res));
  const auto j1 = static_cast<long>(std::ceil(spec.sizeY / 2 / res));
  const auto offset = static_cast<long>(tree.coordToKey(0.0));  // key of cell index 0
  const auto cell = [res](double z) { return static_cast<long>(std::floor(z / res)); };

  // Tiles aligned to kTile keys, so that each tile fills one subtree of the octree.
  const auto alignDown = [&](long i) { return (i + offset) / kTile * kTile - offset; };
  constexpr int kSide = kTile + 2;
  std::vector<long> top(static_cast<std::size_t>(kSide * kSide));
  std::vector<const Ramp*> ramps;
  std::vector<const Primitive*> prims;
  for (long tj = alignDown(j0); tj < j1; tj += kTile) {
    for (long ti = alignDown(i0); ti < i1; ti += kTile) {
      const double tx0 = (ti - 1) * res, tx1 = (ti + kTile + 1) * res;
      const double ty0 = (tj - 1) * res, ty1 = (tj + kTile + 1) * res;
      ramps.clear();
      for (const Ramp& r : layout.ramps) {
        const double hx = (r.alongY ? r.width : r.length) / 2, hy = (r.alongY ? r.length : r.width) / 2;
        if (r.cx + hx >= tx0 && r.cx - hx <= tx1 && r.cy + hy >= ty0 && r.cy - hy <= ty1) ramps.push_back(&r);
      }
      prims.clear();
      for (const Primitive& p : layout.primitives) {
        if (p.x1 >= tx0 && p.x0 <= tx1 && p.y1 >= ty0 && p.y0 <= ty1) prims.push_back(&p);
      }
      // The ground's top cell in each column of the tile and its one-column border.
      for (int b = 0; b < kSide; ++b) {
        for (int a = 0; a < kSide; ++a) {
          const double x = (ti - 1 + a + 0.5) * res, y = (tj - 1 + b + 0.5) * res;
          top[static_cast<std::size_t>(b * kSide + a)] = cell(ground.height(x, y, ramps));
        }
      }
      for (int b = 1; b <= kTile; ++b) {
        const long j = tj - 1 + b;
        if (j < j0 || j >= j1) continue;
        for (int a = 1; a <= kTile; ++a) {
          const long i = ti - 1 + a;
          if (i < i0 || i >= i1) continue;
          const auto at = [&](int da, int db) {
            return top[static_cast<std::size_t>((b + db) * kSide + a + da)];
          };
          const long kt = at(0, 0);
          // Down to the lowest 4-neighbour, so that the surface has no gaps on a slope.
          long kb = std::min({kt, at(-1, 0), at(1, 0), at(0, -1), at(0, 1)});
          if (i == i0 || i == i1 - 1 || j == j0 || j == j1 - 1) kb = std::min(kb, kt);
          octomap::OcTreeKey key(static_cast<octomap::key_type>(i + offset),
                                 static_cast<octomap::key_type>(j + offset), 0);
          const auto setCells = [&](long from, long to) {
            for (long k = from; k <= to; ++k) {
              key[2] = static_cast<octomap::key_type>(k + offset);
              tree.setNodeValue(key, occupied, true);
              ++world.occupiedCells;
            }
          };
          setCells(kb, kt);
          const double x = (static_cast<double>(i) + 0.5) * res, y = (static_cast<double>(j) + 0.5) * res;
          for (const Primitive* p : prims) {
            double z0 = 0, z1 = 0;
            if (!span(*p, x, y, z0, z1)) continue;
            // Cells whose centres lie in [z0, z1]; grounded parts start right above the ground.
            const long from = p->grounded ? kt + 1 : static_cast<long>(std::ceil(z0 / res - 0.5));
            const long to = static_cast<long>(std::floor(z1 / res - 0.5));
            setCells(std::max(from, kt + 1), to);
          }
        }
      }
    }
  }
  tree.updateInnerOccupancy();
  tree.prune();
  return world;
}

}  // namespace voxbench::env
