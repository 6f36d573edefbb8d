// `voxbench bench ground-truth --problems DB --method M... [--space S] [--first N] [--csv FILE]`: the
// ground-truth methods measured on the problems of a problems database (`run --problems-only`).
// Each METHOD:PLANNER:SECONDS[:RUNS][:CHECKER] (e.g. shortcut:InformedRRTstar:16:4:voxel) runs on
// every problem in its own seeded child, planning with CHECKER (default: the database's); the path
// is checked again by the validators with the database's checker. Per state space and method
// it prints the median metres as 100 x metres / the database's ground truth and / the best path
// any method (or the database) found, the median gap to the certified lower bound (vb_bounds), the
// seconds it took, and paths found invalid (exit 1 on any).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <ompl/util/Console.h>

#include "command.hpp"
#include "planning_world.hpp"
#include "sample_stats.hpp"
#include "voxbench/bench/ground_truth.hpp"
#include "voxbench/bench/isolate.hpp"
#include "voxbench/bench/store.hpp"
#include "voxbench/bench/trial.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/config/planner_names.hpp"
#include "voxbench/core/seed.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/planning/terrain.hpp"

namespace voxbench::app {
namespace {

struct Method {
  std::string text;  // as given
  config::GroundTruth gt;
};

core::Result<Method> parseMethod(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ':');) parts.push_back(part);
  const std::string expected = "--method " + text +
                               ": expected METHOD:PLANNER:SECONDS[:RUNS][:CHECKER], METHOD planner or "
                               "shortcut, CHECKER fcl or voxel (e.g. shortcut:InformedRRTstar:16:4:voxel)";
  Method m{text, {}};
  if (!parts.empty() && (parts.back() == "fcl" || parts.back() == "voxel")) {
    m.gt.checker = parts.back();
    parts.pop_back();
  }
  if (parts.size() < 3 || parts.size() > 4) return core::Error{expected};
  const std::string checkerName = m.gt.checker;
  if (parts[0] == "planner") {
    m.gt = config::defaultGroundTruth(config::GroundTruthMethod::Planner);
  } else if (parts[0] == "shortcut") {
    m.gt = config::defaultGroundTruth(config::GroundTruthMethod::Shortcut);
  } else {
    return core::Error{expected};
  }
  auto planner = config::canonicalPlannerName(parts[1]);
  if (!planner) return core::Error{"--method " + text + ": unknown planner " + parts[1]};
  m.gt.planner = *planner;
  try {
    m.gt.time = std::stod(parts[2]);
    m.gt.runs = parts.size() == 4 ? std::stoi(parts[3]) : 1;
  } catch (const std::exception&) {
    return core::Error{expected};
  }
  if (!(m.gt.time > 0) || m.gt.runs < 1 || (parts.size() == 4 && parts[0] == "planner"))
    return core::Error{expected};
  m.gt.checker = checkerName;
  return m;
}

struct Outcome {
  bool exact = false, valid = false;
  double metres = std::numeric_limits<double>::quiet_NaN(), seconds = 0.0;
};

int benchGroundTruth(const std::string& dbPath, const std::vector<std::string>& methodTexts,
                     const std::string& spaceFilter, const std::string& csvPath, int first) {
  if (first < 0) {
    printError("--first must be at least 0 (0: every problem)");
    return kExitFailure;
  }
  std::vector<Method> methods;
  for (const std::string& t : methodTexts) {
    auto m = parseMethod(t);
    if (!m) {
      printError(m.error().describe());
      return kExitFailure;
    }
    methods.push_back(std::move(m.value()));
  }
  auto store = bench::ResultStore::openReadOnly(dbPath);
  if (!store) {
    printError(store.error().describe());
    return kExitFailure;
  }
  auto yaml = store->meta("config_yaml");
  if (!yaml || !yaml.value()) {
    printError(dbPath + ": holds no configuration (vb_meta.config_yaml): not a voxbench database");
    return kExitFailure;
  }
  auto cfg = config::parseConfig(**yaml, dbPath + ":vb_meta.config_yaml", {}, {.requireFiles = false});
  if (!cfg) {
    printError(cfg.error().describe());
    return kExitFailure;
  }
  auto problems = store->problems();
  if (!problems) {
    printError(problems.error().describe());
    return kExitFailure;
  }
  // The certified lower bounds, where the database has them: the gap of each method's path.
  std::map<std::pair<std::string, int>, double> lower;
  if (auto stored = store->bounds()) {
    for (const bench::ProblemBounds& b : stored.value()) lower[{b.space, b.index}] = b.lower;
  }
  auto world = loadPlanningWorld(cfg.value());
  if (!world) {
    printError(world.error().describe());
    return kExitFailure;
  }
  const env::Map& map = world.value()->map;
  const collision::CollisionChecker& checker = *world.value()->checker;
  const planning::TerrainModel* terrain = world.value()->terrain.get();
  // The checkers the methods plan with, other than the database's.
  std::map<std::string, std::unique_ptr<collision::CollisionChecker>> searchCheckers;
  for (const Method& m : methods) {
    if (m.gt.checker.empty() || m.gt.checker == cfg->collisionChecker || searchCheckers.count(m.gt.checker))
      continue;
    auto made = collision::makeChecker(m.gt.checker, map, cfg->robotBody);
    if (!made) {
      printError(made.error().describe());
      return kExitFailure;
    }
    searchCheckers[m.gt.checker] = std::move(made.value());
  }

  std::FILE* csv = csvPath.empty() ? nullptr : std::fopen(csvPath.c_str(), "w");
  if (!csvPath.empty() && !csv) {
    printError(csvPath + ": cannot write");
    return kExitFailure;
  }
  if (csv) std::fprintf(csv, "space,problem,method,exact,valid,metres,reference_metres,seconds\n");
  // space -> problem -> method -> outcome
  std::map<std::string, std::map<int, std::vector<Outcome>>> results;
  std::map<std::string, std::map<int, double>> reference;
  int invalid = 0;
  std::printf("%-7s %4s %-36s %6s %10s %10s %8s\n", "space", "prob", "method", "valid", "metres", "ref_m",
              "s");
  for (const bench::Problem& p : problems.value()) {
    if (!spaceFilter.empty() && spaceFilter != "all" && p.space != spaceFilter) continue;
    if (first > 0 && p.index >= first) continue;
    const auto space = config::parseSpaceName(p.space);
    if (!space) continue;
    reference[p.space][p.index] = p.gtMetricLength;
    for (const Method& m : methods) {
      bench::TrialSpec spec;
      spec.config = &cfg.value();
      spec.checker = &checker;
      spec.mapResolution = map.resolution();
      spec.terrain = terrain;
      spec.space = *space;
      spec.planner = m.gt.planner;
      spec.timeLimit = m.gt.time;
      spec.start = p.start;
      spec.goal = p.goal;
      spec.problemIndex = p.index;
      spec.runIndex = -2;
      spec.seed = core::deriveSeed(p.seed, {core::hashName(m.text.c_str())}) & 0x7FFFFFFFFFFFFFFFull;
      spec.problemMakerParams = &m.gt.params;
      spec.groundTruth = &m.gt;
      const auto own = searchCheckers.find(m.gt.checker);
      const collision::CollisionChecker* searchChecker =
          own == searchCheckers.end() ? &checker : own->second.get();
      // Seeded, searched and checked in a fresh child: this process never creates an OMPL RNG.
      auto work = [&spec, searchChecker] {
        ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
        bench::seedOmpl(spec.seed);
        bench::TrialSpec search = spec;
        search.checker = searchChecker;
        const bench::RunRecord rec = bench::runGroundTruth(search);
        const bool valid = rec.exact && bench::validPath(spec, rec.path);
        return std::string(valid ? "1" : "0") + bench::toJson(rec);
      };
      const bench::ChildOutcome out =
          bench::runInChild(work, {m.gt.time + cfg->killGrace + 30.0, cfg->maxMemoryMb});
      if (bench::stopRequested()) return kExitFailure;
      Outcome o;
      if (out.kind == bench::ChildOutcome::Kind::Ok && !out.payload.empty()) {
        auto rec = bench::runFromJson(std::string_view(out.payload).substr(1));
        if (rec) {
          o.exact = rec->exact;
          o.valid = out.payload[0] == '1';
          o.metres = rec->metricLength;
          o.seconds = rec->time;
        }
      }
      if (o.exact && !o.valid) ++invalid;
      results[p.space][p.index].push_back(o);
      std::printf("%-7s %4d %-36s %6s %10.3f %10.3f %8.2f\n", p.space.c_str(), p.index, m.text.c_str(),
                  !o.exact ? "none" : (o.valid ? "yes" : "NO"), o.metres, p.gtMetricLength, o.seconds);
      std::fflush(stdout);
      if (csv) {
        std::fprintf(csv, "%s,%d,%s,%d,%d,%.6f,%.6f,%.3f\n", p.space.c_str(), p.index, m.text.c_str(),
                     o.exact, o.valid, o.metres, p.gtMetricLength, o.seconds);
      }
    }
  }
  if (csv) std::fclose(csv);

  std::printf(
      "\nper space and method: median of 100 x metres / the database's ground truth (vs ref) and / the "
      "shortest valid path of any method or the database (vs best); gap: 100 x (metres / the certified lower "
      "bound - 1); seconds per problem\n");
  std::printf("%-7s %-36s %5s %8s %8s %8s %8s %8s %8s %7s\n", "space", "method", "exact", "vs_ref", "vs_best",
              "max_best", "gap_%", "med_s", "max_s", "invalid");
  for (const auto& [space, byProblem] : results) {
    for (std::size_t k = 0; k < methods.size(); ++k) {
      std::vector<double> vsRef, vsBest, secs, gaps;
      int exact = 0, bad = 0;
      for (const auto& [index, outcomes] : byProblem) {
        double best = reference[space][index];
        for (const Outcome& o : outcomes) {
          if (o.exact && o.valid) best = std::min(best, o.metres);
        }
        const Outcome& o = outcomes[k];
        secs.push_back(o.seconds);
        if (!o.exact) continue;
        ++exact;
        if (!o.valid) {
          ++bad;
          continue;
        }
        vsRef.push_back(100.0 * o.metres / reference[space][index]);
        vsBest.push_back(100.0 * o.metres / best);
        if (const auto lb = lower.find({space, index}); lb != lower.end() && lb->second > 0)
          gaps.push_back(100.0 * (o.metres / lb->second - 1));
      }
      std::printf("%-7s %-36s %2d/%-2zu %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %7d\n", space.c_str(),
                  methods[k].text.c_str(), exact, byProblem.size(), median(vsRef), median(vsBest),
                  maxOf(vsBest), median(gaps), median(secs), maxOf(secs), bad);
    }
  }
  if (invalid > 0) {
    std::fprintf(stderr, "bench ground-truth: %d path(s) failed the validators\n", invalid);
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

void addBenchGroundTruthCommand(CLI::App& app, int& exitCode) {
  auto* cmd = benchCommand(app)->add_subcommand(
      "ground-truth", "Ground-truth methods on the problems of a problems database: metres against seconds");
  auto db = std::make_shared<std::string>();
  auto methods = std::make_shared<std::vector<std::string>>();
  auto space = std::make_shared<std::string>("all");
  auto csv = std::make_shared<std::string>();
  cmd->add_option("--problems", *db, "Problems database (voxbench run CONFIG --problems-only)")->required();
  cmd->add_option("--method", *methods,
                  "METHOD:PLANNER:SECONDS[:RUNS][:CHECKER], METHOD planner or shortcut, CHECKER fcl or "
                  "voxel; repeatable")
      ->required();
  cmd->add_option("--space", *space, "Only this state space (SE2, SE3, DUBINS, REEDS, all)");
  cmd->add_option("--csv", *csv, "Also write one row per problem and method to this CSV file");
  auto first = std::make_shared<int>(0);
  cmd->add_option("--first", *first, "Only the first N problems of each space (0: all)")
      ->capture_default_str();
  cmd->callback([db, methods, space, csv, first, &exitCode] {
    bench::stopOnTerminationSignals();
    exitCode = benchGroundTruth(*db, *methods, *space, *csv, *first);
  });
}

}  // namespace voxbench::app
