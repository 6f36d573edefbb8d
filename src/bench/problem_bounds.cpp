#include "voxbench/bench/problem_bounds.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <random>

#include <ompl/base/ScopedState.h>

#include "voxbench/bench/store.hpp"
#include "voxbench/bounds/lower_bound.hpp"
#include "voxbench/core/bounded.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/planning/space.hpp"

namespace voxbench::bench {
namespace ob = ompl::base;
namespace {
// Shortcut attempts on each problem's best known path (about a second with FCL on the paper configs).
constexpr int kShortenAttempts = 2000;
// Metres an improved path must gain to be named so (below it, rounding).
constexpr double kMinGain = 1e-4;
}  // namespace

std::optional<double> validPathMetres(const planning::PlanningContext& ctx, const Problem& problem,
                                      const std::vector<core::Pose>& path, double goalTolerance) {
  if (path.empty()) return std::nullopt;
  const ob::SpaceInformation& si = *ctx.si;
  ob::ScopedState<> a(ctx.space), b(ctx.space), start(ctx.space), goal(ctx.space);
  planning::setPose(ctx, problem.start, start.get());
  planning::setPose(ctx, problem.goal, goal.get());
  planning::setPose(ctx, path.front(), a.get());
  if (si.distance(a.get(), start.get()) > 1e-6 || !si.isValid(a.get())) return std::nullopt;
  double metres = 0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    planning::setPose(ctx, path[k], b.get());
    if (!si.isValid(b.get()) || !si.checkMotion(a.get(), b.get())) return std::nullopt;
    metres += planning::metricDistance(ctx, a.get(), b.get());
    a = b;
  }
  // 1e-6: the pose round trip (SE3: rotation matrix to angles and back) moves a state by ~1e-8.
  if (si.distance(a.get(), goal.get()) > goalTolerance + 1e-6) return std::nullopt;
  return metres;
}

std::vector<core::Pose> goalRegionPrefix(const planning::PlanningContext& ctx, const Problem& problem,
                                         const std::vector<core::Pose>& path, double goalTolerance) {
  if (path.size() < 2) return {};
  const ob::SpaceInformation& si = *ctx.si;
  // 1e-6 inside the region: the pose round trip moves a state by ~1e-8.
  const double inside = goalTolerance - 1e-6;
  ob::ScopedState<> a(ctx.space), b(ctx.space), s(ctx.space), goal(ctx.space);
  planning::setPose(ctx, problem.goal, goal.get());
  auto reached = [&](const ob::State* x) { return si.distance(x, goal.get()) <= inside; };
  planning::setPose(ctx, path.front(), a.get());
  if (reached(a.get())) return {};
  for (std::size_t k = 1; k < path.size(); ++k) {
    planning::setPose(ctx, path[k], b.get());
    // Samples a quarter of the motion-check resolution apart find the first one in the region;
    // bisection then finds where the motion enters it.
    const double travel = si.distance(a.get(), b.get());
    const int n = std::max(1, static_cast<int>(std::ceil(4 * travel / std::max(1e-9, ctx.motionResolution))));
    double lo = 0.0, hi = -1.0;
    for (int i = 1; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      ctx.space->interpolate(a.get(), b.get(), t, s.get());
      if (reached(s.get())) {
        hi = t;
        break;
      }
      lo = t;
    }
    if (hi >= 0) {
      for (int i = 0; i < 30; ++i) {
        const double t = (lo + hi) / 2;
        ctx.space->interpolate(a.get(), b.get(), t, s.get());
        (reached(s.get()) ? hi : lo) = t;
      }
      if (hi >= 1.0 && k + 1 == path.size()) return {};  // it enters the region at its end
      ctx.space->interpolate(a.get(), b.get(), hi, s.get());
      std::vector<core::Pose> prefix(path.begin(), path.begin() + static_cast<std::ptrdiff_t>(k));
      prefix.push_back(planning::poseOf(ctx, s.get()));
      return prefix;
    }
    a = b;
  }
  return {};
}

std::vector<core::Pose> shortenPath(const planning::PlanningContext& ctx, const std::vector<core::Pose>& path,
                                    int attempts, std::uint64_t seed) {
  const ob::SpaceInformation& si = *ctx.si;
  std::vector<ob::State*> states;
  for (const core::Pose& p : path) {
    states.push_back(si.allocState());
    planning::setPose(ctx, p, states.back());
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ob::State* a = si.allocState();
  ob::State* b = si.allocState();
  for (int it = 0; it < attempts && states.size() >= 3; ++it) {
    // Two points of the path by arc length (metres), on different segments.
    std::vector<double> at(states.size(), 0.0);
    for (std::size_t k = 1; k < states.size(); ++k)
      at[k] = at[k - 1] + planning::metricDistance(ctx, states[k - 1], states[k]);
    const double total = at.back();
    if (!(total > 0)) break;
    double t1 = u(rng) * total, t2 = u(rng) * total;
    if (t1 > t2) std::swap(t1, t2);
    const std::size_t i =
        static_cast<std::size_t>(std::upper_bound(at.begin(), at.end(), t1) - at.begin()) - 1;
    const std::size_t j =
        static_cast<std::size_t>(std::upper_bound(at.begin(), at.end(), t2) - at.begin()) - 1;
    if (j >= states.size() - 1 || i >= j) continue;
    auto point = [&](std::size_t k, double t, ob::State* out) {
      const double len = at[k + 1] - at[k];
      ctx.space->interpolate(states[k], states[k + 1], len > 0 ? (t - at[k]) / len : 0.0, out);
    };
    point(i, t1, a);
    point(j, t2, b);
    const double direct = planning::metricDistance(ctx, a, b);
    if (!(direct < (t2 - t1) * (1 - 1e-9))) continue;
    if (!si.isValid(a) || !si.isValid(b) || !si.checkMotion(states[i], a) || !si.checkMotion(a, b) ||
        !si.checkMotion(b, states[j + 1]))
      continue;
    // states[0..i], a, b, states[j + 1..]
    std::vector<ob::State*> next(states.begin(), states.begin() + static_cast<std::ptrdiff_t>(i) + 1);
    next.push_back(si.cloneState(a));
    next.push_back(si.cloneState(b));
    for (std::size_t k = i + 1; k <= j; ++k) si.freeState(states[k]);
    next.insert(next.end(), states.begin() + static_cast<std::ptrdiff_t>(j) + 1, states.end());
    states = std::move(next);
  }
  si.freeState(a);
  si.freeState(b);
  std::vector<core::Pose> out;
  for (ob::State* st : states) {
    out.push_back(planning::poseOf(ctx, st));
    si.freeState(st);
  }
  return out;
}

core::Status updateBounds(ResultStore& store, const config::BenchmarkConfig& config, const env::Map& map,
                          const collision::CollisionChecker& checker, const planning::TerrainModel* terrain,
                          config::SpaceType space, const std::function<void(const std::string&)>& note) {
  const std::string spaceStr(config::spaceName(space));
  auto problems = store.problems();
  if (!problems) return problems.error();
  auto stored = store.bounds();
  if (!stored) return stored.error();
  std::map<int, ProblemBounds> known;
  for (ProblemBounds& b : stored.value()) {
    if (b.space == spaceStr) known[b.index] = std::move(b);
  }
  auto runs = store.runs();
  if (!runs) return runs.error();
  auto ctx = planning::makeContext(space, config, checker, map.resolution(), terrain);
  bounds::LowerBoundOptions options;
  options.motionSlack = ctx->motionResolution / 2;
  std::optional<bounds::Relaxation> relaxation;  // built once per space, for the first problem
  for (const Problem& p : problems.value()) {
    if (p.space != spaceStr) continue;
    // The stored best path is a candidate again (a merged or earlier one); the lower bound is this
    // voxbench's, also for a database an older one made.
    const ProblemBounds previous = known.count(p.index) ? known[p.index] : ProblemBounds{};
    ProblemBounds b;
    b.space = spaceStr;
    b.index = p.index;
    if (!relaxation) relaxation.emplace(bounds::prepareRelaxation(map, config, space, options));
    const bounds::LowerBound lb = bounds::computeLowerBound(*relaxation, p.start, p.goal);
    b.lower = lb.metres;
    b.lowerMethod = lb.method;
    b.lowerSeconds = lb.seconds + relaxation->seconds();  // what it costs alone
    // The raw path: the motions the ground-truth validator accepted (old databases: the drawn one).
    const std::vector<core::Pose>& gtPath = p.gtRawPath.empty() ? p.gtPath : p.gtRawPath;
    // `improve`: each valid path is also cut where it enters the goal region, and the best one is
    // shortened; both make new motions, which are validated again like the stored ones.
    auto findUpper = [&](int improve) {  // 0: as stored, 1: cut at the goal region, 2: and shortened
      b.upper = std::numeric_limits<double>::quiet_NaN();
      b.upperSource.clear();
      b.upperPath.clear();
      auto consider = [&](const std::vector<core::Pose>& path, const std::string& source) {
        const auto whole = validPathMetres(*ctx, p, path, config.goalTolerance);
        if (!whole) return false;
        bool better = false;
        if (!(*whole >= b.upper)) {
          b.upper = *whole;
          b.upperSource = source;
          b.upperPath = path;
          better = true;
        }
        if (improve < 1) return better;
        const std::vector<core::Pose> prefix = goalRegionPrefix(*ctx, p, path, config.goalTolerance);
        if (prefix.empty()) return better;
        if (auto m = validPathMetres(*ctx, p, prefix, config.goalTolerance); m && *m < b.upper - kMinGain) {
          b.upper = *m;
          b.upperSource = source + " to the goal region";
          b.upperPath = prefix;
          better = true;
        }
        return better;
      };
      const std::vector<core::Pose>* best = nullptr;
      std::string bestSource;
      auto keep = [&](const std::vector<core::Pose>& path, const std::string& source) {
        if (consider(path, source)) {
          best = &path;
          bestSource = source;
        }
      };
      if (!previous.upperPath.empty()) keep(previous.upperPath, previous.upperSource);
      keep(gtPath, "ground truth (" + p.gtPlanner + ")");
      for (const StoredRun& r : runs.value()) {
        const RunRecord& rec = r.record;
        if (rec.space != spaceStr || rec.problemIndex != p.index || rec.status != RunStatus::ExactSolution)
          continue;
        keep(rec.path, rec.planner + " run " + std::to_string(rec.runIndex));
      }
      if (improve >= 2 && best != nullptr) {
        // The source of the path it came from, named once: "RRTstar run 2 shortened".
        std::string from = bestSource.substr(0, bestSource.find(" to the goal region"));
        if (!from.ends_with(" shortened")) from += " shortened";
        const double before = b.upper;
        const std::vector<core::Pose> shorter = shortenPath(*ctx, *best, kShortenAttempts, p.seed);
        const ProblemBounds kept = b;
        consider(shorter, from);
        if (!(b.upper < before - kMinGain)) b = kept;
      }
    };
    // OMPL 1.5.2's Dubins and Reeds-Shepp curves abort on some pairs of states (assertions): there
    // the new motions are tried in a child first, and made here only when it finishes.
    const bool curves = space == config::SpaceType::Dubins || space == config::SpaceType::Reeds;
    int improve = 2;
    while (curves && improve > 0) {
      const core::BoundedEnd end =
          core::runBounded([&] { findUpper(improve); }, {std::chrono::seconds(300), std::size_t{1} << 30});
      if (end == core::BoundedEnd::Finished) break;
      --improve;
      const char* how = end == core::BoundedEnd::Crashed    ? "crashed in a child (an OMPL assertion)"
                        : end == core::BoundedEnd::TimedOut ? "took over 300 s in a child"
                                                            : "ran out of memory in a child";
      note(spaceStr + " problem " + std::to_string(p.index) + ": " +
           (improve == 1 ? "shortening the best known path" : "cutting the paths at the goal region") + " " +
           how + "; left out");
    }
    findUpper(improve);
    if (auto s = store.putBounds(b); !s) return s.error();
    char line[512];
    std::snprintf(line, sizeof line,
                  "%s problem %d: lower bound %.3f m (%s, %.2f s), best known %.3f m (%s), gap %.2f%%",
                  spaceStr.c_str(), p.index, b.lower, b.lowerMethod.c_str(), b.lowerSeconds, b.upper,
                  b.upperSource.empty() ? "none valid" : b.upperSource.c_str(), 100.0 * b.gap());
    note(line);
  }
  return {};
}

}  // namespace voxbench::bench
