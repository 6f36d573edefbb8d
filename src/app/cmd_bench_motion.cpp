// `voxbench bench motion --map MAP [--motions N] [--space SE2|SE3|DUBINS|REEDS|all]`: the
// step-by-step motion validator (the reference) and the fast one, each with the FCL and the voxel
// checker, on the same seeded random motions (planning::sampleMotions()); prints motions per second,
// checks and time per motion for both checkMotion overloads, and every disagreement: fast against
// step-by-step (answer, lastValid fraction and state) and voxel against FCL. Exits 1 on any.
// FCL, about 50x slower, takes every --fcl-every-th motion.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/util/Console.h>

#include "command.hpp"
#include "voxbench/collision/fcl_checker.hpp"
#include "voxbench/collision/tools/pose_file.hpp"
#include "voxbench/collision/voxel_checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/planning/motion_sampler.hpp"
#include "voxbench/planning/space.hpp"
#include "voxbench/planning/validity.hpp"

namespace voxbench::app {
namespace {
namespace ob = ompl::base;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string map, box = "1.0,0.7,0.5", space = "all";
  std::size_t motions = 1000000;
  std::size_t fclEvery = 50;
  std::uint64_t seed = 1;
  double length = 5.0;
  double resolution = 0.0;  // 0: the map's
  double turningRadius = 1.5;
  double robotZ = std::numeric_limits<double>::quiet_NaN();
  bool noClearance = false, noBisect = false, noCurveOnce = false;
};

// One validator's answers on one chunk: the bool overload, then the lastValid one.
struct Answers {
  std::vector<char> ok, okLast;
  std::vector<double> fraction;
  std::vector<std::vector<double>> state;
};

// Time and counts of one validator on one overload.
struct Tally {
  double seconds = 0.0;
  std::uint64_t motions = 0, checks = 0;
};

struct Runner {
  const char* validator;
  const char* checker;
  const planning::CountingMotionValidator* v;
  const ob::SpaceInformation* si;
  bool everyMotion;  // else only every fclEvery-th
  Tally any, last;
};

constexpr std::size_t kChunk = 8192;

bool sameState(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!(a[i] == b[i]) && !(std::isnan(a[i]) && std::isnan(b[i]))) return false;
  }
  return true;
}

// Runs `r` on motions [begin, end) of `from`/`to`, timing each overload over the chunk.
void runChunk(Runner& r, const std::vector<ob::State*>& from, const std::vector<ob::State*>& to,
              std::size_t begin, std::size_t end, std::size_t every, Answers& out) {
  const std::size_t n = end - begin;
  out.ok.assign(n, 0);
  out.okLast.assign(n, 0);
  out.fraction.assign(n, std::nan(""));
  out.state.assign(n, {});
  auto wanted = [&](std::size_t i) { return r.everyMotion || i % every == 0; };
  planning::MotionStats s0 = r.v->stats();
  auto t0 = Clock::now();
  for (std::size_t i = begin; i < end; ++i) {
    if (wanted(i)) out.ok[i - begin] = r.v->checkMotion(from[i], to[i]) ? 1 : 0;
  }
  auto t1 = Clock::now();
  planning::MotionStats s1 = r.v->stats();
  r.any.seconds += std::chrono::duration<double>(t1 - t0).count();
  r.any.motions += s1.motions - s0.motions;
  r.any.checks += s1.checks - s0.checks;
  ob::State* lastState = r.si->allocState();
  double seconds = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    if (!wanted(i)) continue;
    std::pair<ob::State*, double> lastValid(lastState, std::nan(""));
    r.si->getStateSpace()->copyState(lastState, from[i]);  // the same contents before each call
    const auto a = Clock::now();
    const bool ok = r.v->checkMotion(from[i], to[i], lastValid);
    seconds += std::chrono::duration<double>(Clock::now() - a).count();
    out.okLast[i - begin] = ok ? 1 : 0;
    out.fraction[i - begin] = lastValid.second;
    if (!ok) r.si->getStateSpace()->copyToReals(out.state[i - begin], lastState);
  }
  r.si->freeState(lastState);
  planning::MotionStats s2 = r.v->stats();
  r.last.seconds += seconds;
  r.last.motions += s2.motions - s1.motions;
  r.last.checks += s2.checks - s1.checks;
}

// Differences between two validators' answers on the motions both ran.
std::size_t compare(const Answers& a, const Answers& b, std::size_t begin, std::size_t every, bool all,
                    const char* what, std::size_t& printed) {
  std::size_t d = 0;
  for (std::size_t k = 0; k < a.ok.size(); ++k) {
    if (!all && (begin + k) % every != 0) continue;
    const bool same =
        a.ok[k] == b.ok[k] && a.okLast[k] == b.okLast[k] &&
        (a.fraction[k] == b.fraction[k] || (std::isnan(a.fraction[k]) && std::isnan(b.fraction[k]))) &&
        sameState(a.state[k], b.state[k]);
    if (same) continue;
    ++d;
    if (printed++ < 10) {
      std::printf("DISAGREE %s motion %zu: ok %d/%d, lastValid ok %d/%d, fraction %.17g/%.17g\n", what,
                  begin + k, a.ok[k], b.ok[k], a.okLast[k], b.okLast[k], a.fraction[k], b.fraction[k]);
    }
  }
  return d;
}

void printRow(const Runner& r) {
  auto rate = [](const Tally& t) { return t.seconds > 0 ? static_cast<double>(t.motions) / t.seconds : 0.0; };
  auto per = [](const Tally& t) {
    return t.motions ? static_cast<double>(t.checks) / static_cast<double>(t.motions) : 0.0;
  };
  auto us = [](const Tally& t) { return t.motions ? 1e6 * t.seconds / static_cast<double>(t.motions) : 0.0; };
  std::printf("  %-13s %-6s | %12.0f %9.1f %9.2f | %12.0f %9.1f %9.2f | %9zu\n", r.validator, r.checker,
              rate(r.any), per(r.any), us(r.any), rate(r.last), per(r.last), us(r.last),
              static_cast<std::size_t>(r.any.motions));
}

int benchMotion(const Options& opt) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  auto box = collision::parseBoxSize(opt.box);
  if (!box) {
    printError("--box: " + box.error().describe());
    return kExitFailure;
  }
  std::vector<config::SpaceType> spaces;
  if (opt.space == "all" || opt.space == "ALL") {
    spaces = {config::SpaceType::SE2, config::SpaceType::SE3, config::SpaceType::Dubins,
              config::SpaceType::Reeds};
  } else if (auto s = config::parseSpaceName(opt.space)) {
    spaces = {*s};
  } else {
    printError("--space '" + opt.space + "': expected SE2, SE3, DUBINS, REEDS or all");
    return kExitFailure;
  }
  if (opt.fclEvery == 0 || opt.length < 0 || opt.resolution < 0 || opt.turningRadius <= 0) {
    printError("--fcl-every must be >= 1, --length and --resolution >= 0, --turning-radius > 0");
    return kExitFailure;
  }
  auto loaded = env::loadMap(opt.map);
  if (!loaded) {
    printError(loaded.error().describe());
    return kExitFailure;
  }
  const env::Map& map = loaded.value();
  const collision::VoxelChecker voxel(map, box.value());
  const collision::FclChecker fcl(map, box.value());
  const double resolution = opt.resolution > 0 ? opt.resolution : map.resolution();
  config::BenchmarkConfig cfg;
  const core::Aabb& mb = map.bounds();
  cfg.bounds = {mb.min.x, mb.max.x, mb.min.y, mb.max.y, mb.min.z, mb.max.z, -M_PI, M_PI};
  cfg.robotBody = box.value();
  cfg.robotZ = std::isnan(opt.robotZ) ? planning::nearSurfaceZ(map, voxel, opt.seed) : opt.robotZ;
  cfg.minTurningRadius = opt.turningRadius;
  cfg.motionCheckResolution = resolution;
  planning::FastMotionValidator::Options fastOptions;
  fastOptions.clearance = !opt.noClearance;
  fastOptions.bisect = !opt.noBisect;
  fastOptions.curveOnce = !opt.noCurveOnce;

  std::printf("map:        %s (%.1f x %.1f x %.1f m at %.3f m)\n", opt.map.c_str(), mb.size().x, mb.size().y,
              mb.size().z, map.resolution());
  std::printf(
      "box:        %.3f x %.3f x %.3f m; planar box centre at z %.3f m; motion resolution %.3f m; "
      "turning radius %.2f m\n",
      box->x, box->y, box->z, cfg.robotZ, resolution, cfg.minTurningRadius);
  std::printf(
      "motions:    %zu in all (seed %llu), up to %.1f m, a quarter each open/near x straight/rotating; "
      "FCL on every %zu-th\n",
      opt.motions, static_cast<unsigned long long>(opt.seed), opt.length, opt.fclEvery);
  std::printf(
      "fast:       clearance skipping %s, bisection %s, curve once %s; voxel clearance() at the map's "
      "centre: %.3f m\n",
      fastOptions.clearance ? "on" : "off", fastOptions.bisect ? "on" : "off",
      fastOptions.curveOnce ? "on" : "off",
      voxel.clearance({0.5 * (mb.min.x + mb.max.x), 0.5 * (mb.min.y + mb.max.y), cfg.robotZ, 0, 0, 0}));
  std::size_t disagreements = 0;
  const std::size_t perSpace = opt.motions / spaces.size();
  for (config::SpaceType type : spaces) {
    auto ctxV =
        planning::makeContext(type, cfg, voxel, map.resolution(), nullptr, planning::MotionCheck::Step);
    auto ctxF = planning::makeContext(type, cfg, fcl, map.resolution(), nullptr, planning::MotionCheck::Step);
    const double radius = planning::sweepRadius(type, box.value());
    auto fastV = std::make_shared<planning::FastMotionValidator>(ctxV->si, *ctxV, resolution, radius,
                                                                 cfg.minTurningRadius, fastOptions);
    auto fastF = std::make_shared<planning::FastMotionValidator>(ctxF->si, *ctxF, resolution, radius,
                                                                 cfg.minTurningRadius, fastOptions);
    std::vector<Runner> runners = {
        {"step-by-step", "voxel", ctxV->motion.get(), ctxV->si.get(), true, {}, {}},
        {"fast", "voxel", fastV.get(), ctxV->si.get(), true, {}, {}},
        {"step-by-step", "fcl", ctxF->motion.get(), ctxF->si.get(), false, {}, {}},
        {"fast", "fcl", fastF.get(), ctxF->si.get(), false, {}, {}}};
    const auto motions = planning::sampleMotions(*ctxV, map, perSpace, opt.length,
                                                 opt.seed * 4 + static_cast<std::uint64_t>(type));
    std::vector<ob::State*> from(motions.size()), to(motions.size());
    double steps = 0.0;
    for (std::size_t i = 0; i < motions.size(); ++i) {
      from[i] = ctxV->si->allocState();
      to[i] = ctxV->si->allocState();
      planning::setPose(*ctxV, motions[i].from, from[i]);
      planning::setPose(*ctxV, motions[i].to, to[i]);
      steps += planning::motionSteps(*ctxV, from[i], to[i], resolution, radius);
    }
    std::size_t fastVsStep = 0, fastVsStepFcl = 0, voxelVsFcl = 0, printed = 0, valid = 0;
    std::vector<Answers> answers(runners.size());
    for (std::size_t begin = 0; begin < motions.size(); begin += kChunk) {
      const std::size_t end = std::min(begin + kChunk, motions.size());
      for (std::size_t r = 0; r < runners.size(); ++r)
        runChunk(runners[r], from, to, begin, end, opt.fclEvery, answers[r]);
      fastVsStep += compare(answers[1], answers[0], begin, opt.fclEvery, true, "fast/step voxel", printed);
      fastVsStepFcl += compare(answers[3], answers[2], begin, opt.fclEvery, false, "fast/step fcl", printed);
      voxelVsFcl += compare(answers[0], answers[2], begin, opt.fclEvery, false, "voxel/fcl step", printed);
      for (char ok : answers[0].ok) valid += ok ? 1 : 0;
    }
    for (std::size_t i = 0; i < motions.size(); ++i) {
      ctxV->si->freeState(from[i]);
      ctxV->si->freeState(to[i]);
    }
    const double meanSteps = motions.empty() ? 0.0 : steps / static_cast<double>(motions.size());
    std::printf(
        "\n%s: %zu motions, %.1f states each on average (the step-by-step count), %.1f%% valid\n",
        std::string(config::spaceName(type)).c_str(), motions.size(), meanSteps,
        motions.empty() ? 0.0 : 100.0 * static_cast<double>(valid) / static_cast<double>(motions.size()));
    std::printf("  %-13s %-6s | %12s %9s %9s | %12s %9s %9s | %9s\n", "validator", "check", "motions/s",
                "checks", "us", "lastValid/s", "checks", "us", "motions");
    for (const Runner& r : runners) printRow(r);
    std::printf(
        "  disagreements: fast vs step-by-step (voxel) %zu, (fcl) %zu; voxel vs fcl (step-by-step) %zu\n",
        fastVsStep, fastVsStepFcl, voxelVsFcl);
    auto speedup = [&](std::size_t a, std::size_t b, bool last) {
      const Tally& ta = last ? runners[a].last : runners[a].any;
      const Tally& tb = last ? runners[b].last : runners[b].any;
      const double ra = ta.seconds > 0 ? static_cast<double>(ta.motions) / ta.seconds : 0.0;
      const double rb = tb.seconds > 0 ? static_cast<double>(tb.motions) / tb.seconds : 0.0;
      return rb > 0 ? ra / rb : 0.0;
    };
    std::printf(
        "  speed-up: fast+voxel over step+voxel %.1fx (lastValid %.1fx), over step+fcl %.1fx (lastValid "
        "%.1fx)\n",
        speedup(1, 0, false), speedup(1, 0, true), speedup(1, 2, false), speedup(1, 2, true));
    disagreements += fastVsStep + fastVsStepFcl + voxelVsFcl;
  }
  std::printf("\ndisagreements: %zu\n", disagreements);
  return disagreements == 0 ? kExitOk : kExitFailure;
}

}  // namespace

void addBenchMotionCommand(CLI::App& app, int& exitCode) {
  auto opt = std::make_shared<Options>();
  auto* cmd = benchCommand(app)->add_subcommand(
      "motion",
      "Step-by-step vs fast motion validator, with FCL and the voxel checker, on the same random motions");
  cmd->add_option("--map", opt->map, "OctoMap file (.bt or .ot)")->required();
  cmd->add_option("--motions", opt->motions, "Motions in all, shared among the spaces")
      ->capture_default_str();
  cmd->add_option("--space", opt->space, "SE2, SE3, DUBINS, REEDS or all")->capture_default_str();
  cmd->add_option("--box", opt->box, "Box full extents X,Y,Z in metres")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Motion sampling seed")->capture_default_str();
  cmd->add_option("--length", opt->length, "Longest motion, m")->capture_default_str();
  cmd->add_option("--resolution", opt->resolution, "Motion check resolution, m (0: the map's)")
      ->capture_default_str();
  cmd->add_option("--turning-radius", opt->turningRadius, "DUBINS / REEDS turning radius, m")
      ->capture_default_str();
  cmd->add_option("--robot-z", opt->robotZ, "Planar box-centre height, m (default: near the map's surfaces)");
  cmd->add_option("--fcl-every", opt->fclEvery, "FCL runs on every N-th motion")->capture_default_str();
  cmd->add_flag("--no-clearance", opt->noClearance, "Fast validator without clearance skipping");
  cmd->add_flag("--no-bisect", opt->noBisect,
                "Fast validator checks in order (no end state first, no bisection)");
  cmd->add_flag("--no-curve-once", opt->noCurveOnce, "Fast validator interpolates curves afresh per state");
  cmd->callback([opt, &exitCode] { exitCode = benchMotion(*opt); });
}

}  // namespace voxbench::app
