#include "voxbench/planning/terrain.hpp"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "voxbench/env/map.hpp"
#include "voxbench/planning/space.hpp"

namespace voxbench::planning {
namespace ob = ompl::base;

std::string_view verdictName(GroundVerdict v) noexcept {
  switch (v) {
    case GroundVerdict::Ok:
      return "ok";
    case GroundVerdict::NoGround:
      return "no ground";
    case GroundVerdict::TooSteep:
      return "too steep";
    case GroundVerdict::Step:
      return "step";
    case GroundVerdict::OutOfBand:
      return "out of the ground band";
    case GroundVerdict::Tilted:
      return "tilted";
  }
  return "?";
}

TerrainModel::TerrainModel(env::ElevationMap elevation, const config::TerrainSettings& settings,
                           core::BoxSize box)
    : elevation_(std::move(elevation)),
      settings_(settings),
      box_(box),
      maxSlope_(settings.maxSlope * M_PI / 180.0) {}

GroundPose TerrainModel::place(double x, double y, double yaw) const {
  GroundPose g;
  g.pose.x = x, g.pose.y = y, g.pose.yaw = yaw;
  const double res = elevation_.resolution();
  // Samples less than a column apart along each of the footprint's axes, so that none is skipped.
  const int nu = static_cast<int>(std::ceil(box_.x / res)) + 2;
  const int nv = static_cast<int>(std::ceil(box_.y / res)) + 2;
  constexpr int kMaxSide = 64;  // a wider footprint is sampled at 64 points a side
  const int su = std::min(nu, kMaxSide), sv = std::min(nv, kMaxSide);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  double hs[kMaxSide][kMaxSide];
  double dxs[kMaxSide][kMaxSide], dys[kMaxSide][kMaxSide];
  // Least squares z = a + b dx + c dy over the samples (dx, dy from the centre).
  double s1 = 0, sx = 0, syy = 0, sxx = 0, sxy = 0, sz = 0, sxz = 0, syz = 0, sy2 = 0;
  for (int a = 0; a < su; ++a) {
    const double u = -box_.x / 2 + box_.x * a / (su - 1);
    for (int b = 0; b < sv; ++b) {
      const double v = -box_.y / 2 + box_.y * b / (sv - 1);
      int i = 0, j = 0;
      const float h = elevation_.cellOf(x + u * cy - v * sy, y + u * sy + v * cy, i, j) ? elevation_.at(i, j)
                                                                                        : env::kNoGround;
      if (std::isnan(h)) {
        g.pose.z = 0.0;
        g.verdict = GroundVerdict::NoGround;
        return g;
      }
      // The plane goes through the columns' centres, where their heights are measured.
      const double dx = elevation_.centreX(i) - x, dy = elevation_.centreY(j) - y;
      hs[a][b] = h, dxs[a][b] = dx, dys[a][b] = dy;
      s1 += 1, sx += dx, syy += dy, sxx += dx * dx, sxy += dx * dy, sy2 += dy * dy;
      sz += h, sxz += dx * h, syz += dy * h;
    }
  }
  // Solve [s1 sx syy; sx sxx sxy; syy sxy sy2] [a b c]' = [sz sxz syz]' by Cramer's rule.
  const auto det3 = [](double m00, double m01, double m02, double m10, double m11, double m12, double m20,
                       double m21, double m22) {
    return m00 * (m11 * m22 - m12 * m21) - m01 * (m10 * m22 - m12 * m20) + m02 * (m10 * m21 - m11 * m20);
  };
  const double d = det3(s1, sx, syy, sx, sxx, sxy, syy, sxy, sy2);
  const double pa = det3(sz, sx, syy, sxz, sxx, sxy, syz, sxy, sy2) / d;
  const double pb = det3(s1, sz, syy, sx, sxz, sxy, syy, syz, sy2) / d;
  const double pc = det3(s1, sx, sz, sx, sxx, sxz, syy, sxy, syz) / d;
  g.slope = std::atan(std::hypot(pb, pc));
  // Steps: between neighbouring samples, the height change the plane does not explain.
  for (int a = 0; a < su; ++a) {
    for (int b = 0; b < sv; ++b) {
      if (a + 1 < su) {
        const double dh = hs[a + 1][b] - hs[a][b];
        const double plane = pb * (dxs[a + 1][b] - dxs[a][b]) + pc * (dys[a + 1][b] - dys[a][b]);
        g.step = std::max(g.step, std::abs(dh - plane));
      }
      if (b + 1 < sv) {
        const double dh = hs[a][b + 1] - hs[a][b];
        const double plane = pb * (dxs[a][b + 1] - dxs[a][b]) + pc * (dys[a][b + 1] - dys[a][b]);
        g.step = std::max(g.step, std::abs(dh - plane));
      }
    }
  }
  // The box's z axis along the plane's normal n = (-b, -c, 1) / |.|: with R = Rz(yaw) Ry(pitch)
  // Rx(roll), tan(pitch) = -(slope along the heading), sin(roll) = (slope to the left) / |n|.
  const double forward = pb * cy + pc * sy, left = -pb * sy + pc * cy;
  const double norm = std::sqrt(1.0 + pb * pb + pc * pc);
  g.pose.pitch = -std::atan(forward);
  g.pose.roll = std::asin(left / norm);
  // The centre stays above (x, y), `lift` from the plane along its normal.
  const double lift = settings_.clearance + box_.z / 2;
  g.pose.z = pa + lift * norm;
  // A step tilts the fitted plane too: it is named first.
  if (g.step > settings_.maxStep) {
    g.verdict = GroundVerdict::Step;
  } else if (g.slope > maxSlope_) {
    g.verdict = GroundVerdict::TooSteep;
  }
  return g;
}

GroundVerdict TerrainModel::judge(const core::Pose& pose) const {
  if (!elevation_.heightAt(pose.x, pose.y)) return GroundVerdict::NoGround;
  // The face that looks most downwards: the axis whose world z component is largest.
  const std::array<double, 9> r = core::rotation(pose);
  const double half[3] = {box_.x / 2, box_.y / 2, box_.z / 2};
  int down = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(r[6 + k]) > std::abs(r[6 + down])) down = k;
  const int a = (down + 1) % 3, b = (down + 2) % 3;
  const double face = r[6 + down] > 0 ? -half[down] : half[down];
  // Its four corners: the box is in the band when its lowest point above the ground under them is
  // within ground_band of it; a corner over no ground is NoGround.
  double lowest = std::numeric_limits<double>::infinity();
  for (const double sa : {-1.0, 1.0}) {
    for (const double sb : {-1.0, 1.0}) {
      double local[3];
      local[down] = face;
      local[a] = sa * half[a];
      local[b] = sb * half[b];
      const double x = pose.x + r[0] * local[0] + r[1] * local[1] + r[2] * local[2];
      const double y = pose.y + r[3] * local[0] + r[4] * local[1] + r[5] * local[2];
      const double z = pose.z + r[6] * local[0] + r[7] * local[1] + r[8] * local[2];
      const auto h = elevation_.heightAt(x, y);
      if (!h) return GroundVerdict::NoGround;
      lowest = std::min(lowest, z - *h);
    }
  }
  if (std::abs(lowest) > settings_.groundBand) return GroundVerdict::OutOfBand;
  // The angle between the box's z axis and the world's: cos = cos(pitch) cos(roll).
  const double tilt = std::acos(std::clamp(std::cos(pose.pitch) * std::cos(pose.roll), -1.0, 1.0));
  if (tilt > maxSlope_) return GroundVerdict::Tilted;
  return GroundVerdict::Ok;
}

core::Result<std::unique_ptr<TerrainModel>> makeTerrain(const env::Map& map,
                                                        const config::BenchmarkConfig& config) {
  const config::Bounds& b = config.bounds;
  const double margin = 0.5 * std::hypot(config.robotBody.x, config.robotBody.y);
  const std::size_t bytes = env::ElevationMap::estimateBytes(map, b.minx - margin, b.miny - margin,
                                                             b.maxx + margin, b.maxy + margin);
  if (const std::size_t limit = env::availableMemoryBytes(); limit != 0 && bytes > limit) {
    return core::Error{map.source().string() +
                       ": ground_model: terrain: the elevation map under the bounds needs " +
                       std::to_string(bytes >> 20) + " MiB, more than the " + std::to_string(limit >> 20) +
                       " MiB available now"};
  }
  auto elevation =
      env::ElevationMap::build(map, b.minx - margin, b.miny - margin, b.maxx + margin, b.maxy + margin);
  const std::size_t columns = static_cast<std::size_t>(elevation.cellsX()) * elevation.cellsY();
  if (elevation.holes() == columns) {
    const core::Aabb& m = map.bounds();
    std::ostringstream e;
    e << map.source().string()
      << ": ground_model: terrain, but no column of the map under the state space bounds"
      << " (x " << b.minx << " .. " << b.maxx << ", y " << b.miny << " .. " << b.maxy
      << ") holds an occupied cell (no ground); the map's known cells span x " << m.min.x << " .. " << m.max.x
      << ", y " << m.min.y << " .. " << m.max.y << ", z " << m.min.z << " .. " << m.max.z;
    return core::Error{e.str()};
  }
  return std::make_unique<TerrainModel>(std::move(elevation), config.terrain, config.robotBody);
}

TerrainValidityChecker::TerrainValidityChecker(const ob::SpaceInformationPtr& si, const PlanningContext& ctx,
                                               const TerrainModel& terrain,
                                               const collision::CollisionChecker& checker)
    : ob::StateValidityChecker(si), ctx_(ctx), terrain_(terrain), checker_(checker) {}

bool TerrainValidityChecker::isValid(const ob::State* state) const {
  if (!si_->satisfiesBounds(state)) return false;
  if (config::isPlanar(ctx_.type)) {
    const auto* s = state->as<ob::SE2StateSpace::StateType>();
    const GroundPose g = terrain_.place(s->getX(), s->getY(), s->getYaw());
    if (g.verdict != GroundVerdict::Ok) return false;
    checks_.add();
    return !checker_.collides(g.pose);
  }
  const core::Pose p = poseOf(ctx_, state);
  if (terrain_.judge(p) != GroundVerdict::Ok) return false;
  checks_.add();
  return !checker_.collides(p);
}

double groundDistance(const PlanningContext& ctx, const ob::State* a, const ob::State* b) {
  const double flat = metricDistance(ctx, a, b);
  if (!ctx.terrain || !config::isPlanar(ctx.type)) return flat;
  const auto n = std::max(1, static_cast<int>(std::ceil(flat / ctx.motionResolution)));
  ob::State* s = ctx.si->allocState();
  core::Pose prev = poseOf(ctx, a);
  double sum = 0.0;
  for (int i = 1; i <= n; ++i) {
    if (i == n) {
      ctx.si->copyState(s, b);
    } else {
      ctx.space->interpolate(a, b, static_cast<double>(i) / n, s);
    }
    const core::Pose p = poseOf(ctx, s);
    sum += std::sqrt((p.x - prev.x) * (p.x - prev.x) + (p.y - prev.y) * (p.y - prev.y) +
                     (p.z - prev.z) * (p.z - prev.z));
    prev = p;
  }
  ctx.si->freeState(s);
  return sum;
}

}  // namespace voxbench::planning
