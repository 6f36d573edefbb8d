// `voxbench bench collision --map MAP [--poses N] [--box X,Y,Z] [--seed S] [--voxel-only]` and
// `voxbench bench collision --synthetic 1000x1000 [--resolution 0.2]`: FCL and the voxel checker
// on the same seeded poses in one process; prints speed, latency, disagreements, build time and
// memory. Exits 1 on any disagreement. --voxel-only times the voxel checker alone (no FCL, no
// agreement check): quick runs while profiling. --strategies times the voxel checker under each of
// its strategies in turns instead of FCL, and exits 1 if two of them disagree. --baseline-code runs
// the checker's baseline x86-64 code where it would run its x86-64-v3 code.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <octomap/OcTree.h>

#include "command.hpp"
#include "voxbench/collision/fcl_checker.hpp"
#include "voxbench/collision/tools/pose_file.hpp"
#include "voxbench/collision/tools/pose_sampler.hpp"
#include "voxbench/collision/tools/synthetic_map.hpp"
#include "voxbench/collision/voxel_checker.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::app {

namespace {

using Clock = std::chrono::steady_clock;

struct Timing {
  double checksPerSecond = 0.0;
  double p50ns = 0.0, p95ns = 0.0;
  std::size_t collisions = 0;
  std::array<double, 4> kindNs{};     // summed latency per PoseKind
  std::array<double, 4> kindHitNs{};  // of which on colliding poses
};

// Poses per turn: the checkers take turns on the same chunk of poses, so that all of them see the
// machine in the same state (on a shared host its speed drifts by tens of percent over seconds).
// Each turn starts after an untimed replay of the kWarm poses before its chunk.
constexpr std::size_t kChunk = 131072;
constexpr std::size_t kWarm = 16384;  // poses replayed before a turn

// Times each checker on the same poses, chunk by chunk in turns. A checker with `separate` set gets
// an untimed-per-call pass for throughput and answers, then a pass timing every call (its latency
// includes the timer's ~28 ns); the others one pass timing every call, for both (the timer is
// negligible beside FCL's microseconds).
std::vector<Timing> measure(const std::vector<const collision::CollisionChecker*>& checkers,
                            const std::vector<bool>& separate,
                            const std::vector<collision::PoseSample>& poses,
                            std::vector<std::vector<char>>& answers) {
  const std::size_t n = checkers.size();
  std::vector<Timing> t(n);
  std::vector<double> seconds(n, 0.0);
  std::vector<std::vector<double>> latency(n);
  answers.assign(n, std::vector<char>(poses.size(), 0));
  for (auto& l : latency) l.reserve(poses.size());
  for (std::size_t begin = 0; begin < poses.size(); begin += kChunk) {
    const std::size_t end = std::min(begin + kChunk, poses.size());
    for (std::size_t c = 0; c < n; ++c) {
      const collision::CollisionChecker& checker = *checkers[c];
      // The other checker's turn has evicted this one's data from the caches: replaying the poses
      // just before the chunk (untimed) brings back what continuous running would have cached.
      for (std::size_t i = begin - std::min(begin, kWarm); i < begin; ++i) {
        const bool hit = checker.collides(poses[i].pose);
        asm volatile("" : : "r"(hit));
      }
      // One call timed on its own, its latency recorded under its pose kind.
      auto timedCall = [&](std::size_t i) {
        const auto a = Clock::now();
        const bool hit = checker.collides(poses[i].pose);
        latency[c].push_back(static_cast<double>(
            std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - a).count()));
        t[c].kindNs[static_cast<std::size_t>(poses[i].kind)] += latency[c].back();
        if (hit) t[c].kindHitNs[static_cast<std::size_t>(poses[i].kind)] += latency[c].back();
        return hit;
      };
      const auto start = Clock::now();
      for (std::size_t i = begin; i < end; ++i) {
        const bool hit = separate[c] ? checker.collides(poses[i].pose) : timedCall(i);
        answers[c][i] = hit ? 1 : 0;
      }
      seconds[c] += std::chrono::duration<double>(Clock::now() - start).count();
      if (!separate[c]) continue;
      for (std::size_t i = begin; i < end; ++i) {
        const bool hit = timedCall(i);
        asm volatile("" : : "r"(hit));
      }
    }
  }
  for (std::size_t c = 0; c < n; ++c) {
    t[c].checksPerSecond = static_cast<double>(poses.size()) / std::max(seconds[c], 1e-12);
    for (char a : answers[c]) t[c].collisions += static_cast<std::size_t>(a);
    auto& l = latency[c];
    if (l.empty()) continue;
    auto at = [&](double q) {
      const auto k = static_cast<std::size_t>(q * static_cast<double>(l.size() - 1));
      std::nth_element(l.begin(), l.begin() + static_cast<std::ptrdiff_t>(k), l.end());
      return l[k];
    };
    t[c].p50ns = at(0.50);
    t[c].p95ns = at(0.95);
  }
  return t;
}

double mib(std::size_t bytes) {
  return static_cast<double>(bytes) / (1024.0 * 1024.0);
}

// One line per pose kind: its share of collisions (from `answers`) and the voxel checker's latency
// on hits and on free poses, with FCL's latency and the ratio when `fcl` is given.
void printKinds(const std::vector<collision::PoseSample>& poses, const std::vector<char>& answers,
                const Timing& voxel, const Timing* fcl) {
  for (std::size_t k = 0; k < 4; ++k) {
    std::size_t n = 0, hits = 0;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      if (static_cast<std::size_t>(poses[i].kind) != k) continue;
      ++n;
      hits += static_cast<std::size_t>(answers[i]);
    }
    if (n == 0) continue;
    const double dn = static_cast<double>(n), dh = std::max<double>(static_cast<double>(hits), 1.0),
                 dfree = std::max<double>(static_cast<double>(n - hits), 1.0);
    std::printf("  %-12s    %5.1f%% collide", collision::poseKindName(static_cast<collision::PoseKind>(k)),
                100.0 * static_cast<double>(hits) / dn);
    if (fcl != nullptr) std::printf("   fcl %8.0f ns/check", fcl->kindNs[k] / dn);
    std::printf("   voxel %6.0f ns/check (hit %5.0f, free %5.0f)", voxel.kindNs[k] / dn,
                voxel.kindHitNs[k] / dh, (voxel.kindNs[k] - voxel.kindHitNs[k]) / dfree);
    if (fcl != nullptr) std::printf("   ratio %6.1f", fcl->kindNs[k] / std::max(voxel.kindNs[k], 1.0));
    std::printf("\n");
  }
}

// The strategy's name as `bench collision` prints it.
std::string strategyName(const collision::VoxelStrategy& st) {
  using collision::Fallback, collision::RotatedPath, collision::UprightMaps, collision::YawOnlyPath;
  const bool maps = st.uprightMaps == UprightMaps::kAsked, columns = st.fallback == Fallback::kColumns;
  std::string name =
      st.yawOnly != YawOnlyPath::kWalk
          ? (std::string(st.yawOnly == YawOnlyPath::kFlatSweep ? "upright sweep (flat)" : "upright sweep") +
             (maps ? "" : ", no maps"))
          : "";
  if (st.rotated != RotatedPath::kWalk)
    name += std::string(name.empty() ? "rotated sweep" : " + rotated") +
            (st.rotated == RotatedPath::kFlatSweep ? " (flat)" : "");
  if (name.empty()) {
    name = columns ? (maps ? "columns" : "columns, no maps") : "walk";
  } else if (columns) {
    name += " + columns";
  }
  return name + (st.code == collision::Code::kX86V3 ? ", x86-64-v3" : ", baseline x86-64");
}

// What the voxel checker built and chose (`memory`: its memoryBytes()).
void printVoxelReport(const collision::VoxelCheckerReport& r, std::size_t memory) {
  using collision::RotatedPath, collision::YawOnlyPath;
  std::printf("voxel build:      %.1f ms\n", std::chrono::duration<double, std::milli>(r.buildTime).count());
  std::printf("voxel memory:     %.2f MiB (%zu occupied cells, %zu blocks of 4^3", mib(memory),
              r.occupiedCells, r.blocks);
  for (std::size_t level = 0; level < r.nodes.size(); ++level) {
    std::printf(", %zu nodes of %d^3", r.nodes[level], r.nodeSides[level]);
  }
  std::printf(", root %d x %d x %d)\n", r.rootDims[0], r.rootDims[1], r.rootDims[2]);
  const auto& st = r.strategy;
  const bool maps = st.uprightMaps == collision::UprightMaps::kAsked;
  const bool flatUpright = st.yawOnly == YawOnlyPath::kFlatSweep;
  std::printf(
      "                  dense bitmap: %s, probes: %s, row sweep: yaw-only %s, rotated %s; code: %s\n",
      r.denseBitmap ? "yes" : "no (too large)", r.probes ? "yes" : "no",
      st.yawOnly == YawOnlyPath::kWalk
          ? "no"
          : (maps ? (flatUpright ? "yes (flat, after the hit maps)" : "yes (after the hit maps)")
                  : (flatUpright ? "yes (flat, no hit maps)" : "yes (no hit maps)")),
      st.rotated == RotatedPath::kWalk ? "no"
                                       : (st.rotated == RotatedPath::kFlatSweep ? "yes (flat)" : "yes"),
      st.code == collision::Code::kX86V3 ? "x86-64-v3" : "baseline x86-64");
  if (st.fallback == collision::Fallback::kColumns) {
    std::printf(
        "cell columns:     %d x %d cells (cells far apart: %.2f a block), %.2f MiB, in place of the walk\n",
        r.columnSide, r.columnSide,
        static_cast<double>(r.occupiedCells) / static_cast<double>(std::max<std::size_t>(r.blocks, 1)),
        mib(r.columnsBytes));
  }
  std::printf(
      "clearance:        %d^3-cell blocks (%.3f m), %zu distinct tiles of 8^3 blocks, %.2f MiB (field %.2f "
      "MiB)\n",
      r.clearBlock, r.clearBlock * r.resolution, r.clearTiles, mib(r.clearBitsBytes),
      mib(r.distanceFieldBytes));
  auto hitMap = [](const collision::VoxelCheckerReport::MapReport& h) {
    return !h.present ? std::string("none")
                      : std::to_string(h.cellsPerUnit) + "-cell units, " +
                            std::to_string(mib(h.bytes)).substr(0, 4) + " MiB" +
                            (h.everyBrick ? " (every brick)" : "");
  };
  std::printf("hit maps:         inscribed ball: %s; upright cylinder: %s; circumscribed upright: %s\n",
              hitMap(r.ball).c_str(), hitMap(r.upright).c_str(), hitMap(r.nearUpright).c_str());
}

// Times the voxel checker under every strategy, in turns on the same poses (the default one's
// checker is `voxel`); false when two of them disagree on a pose.
bool compareStrategies(const env::Map& map, const core::BoxSize& box, const collision::VoxelChecker& voxel,
                       const std::vector<collision::PoseSample>& poses) {
  using collision::Fallback, collision::RotatedPath, collision::UprightMaps, collision::YawOnlyPath;
  using Strategy = collision::VoxelStrategy;
  constexpr auto kSkipped = UprightMaps::kSkipped;
  std::vector<Strategy> all = {
      {},  // the walk
      {.yawOnly = YawOnlyPath::kSweep},
      {.yawOnly = YawOnlyPath::kSweep, .uprightMaps = kSkipped},
      {.rotated = RotatedPath::kSweep},
      {.yawOnly = YawOnlyPath::kSweep, .rotated = RotatedPath::kSweep},
      {.yawOnly = YawOnlyPath::kSweep, .rotated = RotatedPath::kSweep, .uprightMaps = kSkipped},
      {.fallback = Fallback::kColumns},
      {.fallback = Fallback::kColumns, .uprightMaps = kSkipped},
      {.rotated = RotatedPath::kFlatSweep},
      {.yawOnly = YawOnlyPath::kSweep, .rotated = RotatedPath::kFlatSweep},
  };
  Strategy other = voxel.strategy();  // the default in the other code
  other.code = other.code == collision::Code::kX86V3 ? collision::Code::kBaseline : collision::Code::kX86V3;
  all.push_back(other);
  std::vector<std::unique_ptr<collision::VoxelChecker>> own;
  std::vector<const collision::CollisionChecker*> checkers{&voxel};
  std::vector<std::string> names{strategyName(voxel.strategy()) + " (default)"};
  for (const Strategy& st : all) {
    auto c = std::make_unique<collision::VoxelChecker>(map, box, st);
    if (c->strategy() == voxel.strategy()) continue;  // the default, or what this map turns it into
    bool seen = false;
    for (const auto& o : own) seen = seen || o->strategy() == c->strategy();
    if (seen) continue;
    names.push_back(strategyName(c->strategy()));
    checkers.push_back(c.get());
    own.push_back(std::move(c));
  }
  std::vector<std::vector<char>> answers;
  const auto timings = measure(checkers, std::vector<bool>(checkers.size(), true), poses, answers);
  std::size_t disagreements = 0;
  for (std::size_t c = 1; c < checkers.size(); ++c) {
    for (std::size_t i = 0; i < poses.size(); ++i) disagreements += answers[c][i] != answers[0][i] ? 1 : 0;
  }
  std::printf(
      "poses:            %zu, %.1f%% collide; strategies timed in turns (latency includes ~28 ns of "
      "timer)\n",
      poses.size(), 100.0 * static_cast<double>(timings[0].collisions) / static_cast<double>(poses.size()));
  for (std::size_t c = 0; c < checkers.size(); ++c) {
    std::printf("%-50s %10.0f checks/s   %5.2f x the default\n", names[c].c_str(), timings[c].checksPerSecond,
                timings[c].checksPerSecond / timings[0].checksPerSecond);
    printKinds(poses, answers[0], timings[c], nullptr);
  }
  std::printf("disagreements:    %zu (between strategies)\n", disagreements);
  return disagreements == 0;
}

}  // namespace

void addBenchCollisionCommand(CLI::App& app, int& exitCode) {
  struct Options {
    std::string map, box = "1.5,1.5,0.5", synthetic;
    std::size_t poses = 1000000;
    std::uint64_t seed = 1;
    double resolution = 0.2;
    std::size_t pillars = 20000;
    bool voxelOnly = false;
    bool strategies = false;
    bool baselineCode = false;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = benchCommand(app)->add_subcommand(
      "collision",
      "FCL vs the voxel checker on the same random poses: speed, latency, disagreements, memory");
  auto* mapOpt = cmd->add_option("--map", opt->map, "OctoMap file (.bt or .ot)");
  cmd->add_option("--synthetic", opt->synthetic,
                  "Build a sparse synthetic WxH-metre map instead (e.g. 1000x1000)")
      ->excludes(mapOpt);
  cmd->add_option("--resolution", opt->resolution, "Resolution of the synthetic map (m)")
      ->capture_default_str();
  cmd->add_option("--pillars", opt->pillars, "Pillars in the synthetic map")->capture_default_str();
  cmd->add_option("--poses", opt->poses, "Number of poses (a quarter each: uniform/near-surface x yaw/SE3)")
      ->capture_default_str();
  cmd->add_option("--box", opt->box, "Box full extents X,Y,Z in metres")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Pose sampling seed")->capture_default_str();
  cmd->add_flag("--voxel-only", opt->voxelOnly,
                "Time only the voxel checker (no FCL run, no agreement check; for profiling)");
  cmd->add_flag("--strategies", opt->strategies,
                "Time the voxel checker under each of its strategies instead of FCL, in turns on the same "
                "poses, and check that they agree (which one this map and box should take)");
  cmd->add_flag("--baseline-code", opt->baselineCode,
                "Run the voxel checker's baseline x86-64 code even where the CPU has x86-64-v3 (what a CPU "
                "without it runs)");
  cmd->callback([opt, &exitCode] {
    exitCode = kExitFailure;
    auto box = collision::parseBoxSize(opt->box);
    if (!box) return (void)std::fprintf(stderr, "error: --box: %s\n", box.error().describe().c_str());
    std::unique_ptr<env::Map> map;
    if (!opt->synthetic.empty()) {
      double w = 0, h = 0;
      char x = 0;
      if (std::sscanf(opt->synthetic.c_str(), "%lf%c%lf", &w, &x, &h) != 3 || x != 'x' || w <= 0 || h <= 0 ||
          opt->resolution <= 0) {
        return (void)std::fprintf(stderr, "error: --synthetic '%s': expected WxH in metres, e.g. 1000x1000\n",
                                  opt->synthetic.c_str());
      }
      const auto t0 = Clock::now();
      auto tree = collision::makeSyntheticTree(w, h, opt->resolution, opt->pillars, opt->seed);
      map = std::make_unique<env::Map>(tree, "synthetic:" + opt->synthetic, "OcTree");
      std::printf("synthetic map:    %s m at %.3f m, %zu pillars, built in %.2f s\n", opt->synthetic.c_str(),
                  opt->resolution, opt->pillars, std::chrono::duration<double>(Clock::now() - t0).count());
    } else if (!opt->map.empty()) {
      auto loaded = env::loadMap(opt->map);
      if (!loaded) return (void)std::fprintf(stderr, "error: %s\n", loaded.error().describe().c_str());
      map = std::make_unique<env::Map>(std::move(loaded.value()));
      std::printf("map:              %s\n", opt->map.c_str());
      if (const std::string w = env::staleInnerWarning(*map); !w.empty()) {
        std::fprintf(stderr, "warning: %s: %s; the figures below measure empty space\n", opt->map.c_str(),
                     w.c_str());
      }
    } else {
      return (void)std::fprintf(stderr, "error: bench collision needs --map MAP or --synthetic WxH\n");
    }
    const env::MapStats& s = map->stats();
    const core::Vec3 size = s.bounds.size();
    std::printf("map size:         %.1f x %.1f x %.1f m at %.3f m, %zu occupied leaves, octree %.1f MiB\n",
                size.x, size.y, size.z, s.resolution, s.occupiedLeaves, mib(s.memoryBytes));
    std::printf("box:              %.3f x %.3f x %.3f m\n", box->x, box->y, box->z);

    if (auto fits = collision::checkVoxelBuild(*map, box.value()); !fits) {
      return (void)std::fprintf(stderr, "error: %s\n", fits.error().describe().c_str());
    }
    auto built = std::make_unique<collision::VoxelChecker>(*map, box.value());
    if (opt->baselineCode && built->strategy().code == collision::Code::kX86V3) {  // the same, other code
      collision::VoxelStrategy st = built->strategy();
      st.code = collision::Code::kBaseline;
      built = std::make_unique<collision::VoxelChecker>(*map, box.value(), st);
    }
    const collision::VoxelChecker& voxel = *built;
    printVoxelReport(voxel.report(), voxel.memoryBytes());
    std::fflush(stdout);
    if (opt->poses == 0) {
      exitCode = kExitOk;
      return;
    }
    const auto poses = collision::samplePoses(*map, box.value(), opt->poses, opt->seed);
    std::vector<std::vector<char>> answers;
    if (opt->strategies) {
      exitCode = compareStrategies(*map, box.value(), voxel, poses) ? kExitOk : kExitFailure;
      return;
    }
    if (opt->voxelOnly) {
      const Timing tv = measure({&voxel}, {true}, poses, answers)[0];
      const std::vector<char>& voxelAnswers = answers[0];
      std::printf("poses:            %zu (seed %llu; uniform/near-surface x yaw-only/SE3), %.1f%% collide\n",
                  poses.size(), static_cast<unsigned long long>(opt->seed),
                  100.0 * static_cast<double>(tv.collisions) / static_cast<double>(poses.size()));
      std::printf("voxel:            %12.0f checks/s   p50 %8.0f ns   p95 %8.0f ns\n", tv.checksPerSecond,
                  tv.p50ns, tv.p95ns);
      printKinds(poses, voxelAnswers, tv, nullptr);
      exitCode = kExitOk;
      return;
    }
    const collision::FclChecker fcl(*map, box.value());
    const auto timings = measure({&fcl, &voxel}, {false, true}, poses, answers);
    const Timing &tf = timings[0], &tv = timings[1];
    const std::vector<char>&fclAnswers = answers[0], &voxelAnswers = answers[1];
    std::size_t disagreements = 0;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      if (fclAnswers[i] == voxelAnswers[i]) continue;
      if (++disagreements <= 10) {
        const core::Pose& p = poses[i].pose;
        std::printf("DISAGREE %s pose %.17g,%.17g,%.17g,%.17g,%.17g,%.17g fcl=%d voxel=%d\n",
                    collision::poseKindName(poses[i].kind), p.x, p.y, p.z, p.roll, p.pitch, p.yaw,
                    fclAnswers[i], voxelAnswers[i]);
      }
    }
    std::printf("poses:            %zu (seed %llu; uniform/near-surface x yaw-only/SE3), %.1f%% collide\n",
                poses.size(), static_cast<unsigned long long>(opt->seed),
                100.0 * static_cast<double>(tf.collisions) / static_cast<double>(poses.size()));
    std::printf("fcl:              %12.0f checks/s   p50 %8.0f ns   p95 %8.0f ns\n", tf.checksPerSecond,
                tf.p50ns, tf.p95ns);
    std::printf(
        "voxel:            %12.0f checks/s   p50 %8.0f ns   p95 %8.0f ns   (latency includes ~28 ns of "
        "timer)\n",
        tv.checksPerSecond, tv.p50ns, tv.p95ns);
    printKinds(poses, fclAnswers, tv, &tf);
    std::printf("ratio:            %.1f x\n", tv.checksPerSecond / tf.checksPerSecond);
    std::printf("disagreements:    %zu\n", disagreements);
    exitCode = disagreements == 0 ? kExitOk : kExitFailure;
  });
}

}  // namespace voxbench::app
