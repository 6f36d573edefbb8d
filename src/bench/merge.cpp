#include "voxbench/bench/merge.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

#include "voxbench/bench/experiment.hpp"
#include "voxbench/bench/store.hpp"
#include "voxbench/config/config.hpp"

namespace voxbench::bench {
namespace {
using core::Error;
namespace fs = std::filesystem;

struct Part {
  fs::path path;
  ResultStore store;
  config::BenchmarkConfig config;
  std::string shard;          // vb_meta.shard: "K/N" or "all"
  bool problemsOnly = false;  // vb_meta.role: a part of `run --problems-only`
  std::vector<Problem> problems;
};

// The first line where two texts differ, as "`a` against `b`".
std::string firstDifference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(sa, la)), gb = static_cast<bool>(std::getline(sb, lb));
    if (!ga) la.clear();
    if (!gb) lb.clear();
    if (!ga || !gb || la != lb) return "`" + la + "` against `" + lb + "`";
  }
}

core::Result<Part> openPart(const fs::path& path) {
  auto store = ResultStore::openReadOnly(path);
  if (!store) return store.error();
  auto yaml = store->meta("config_yaml");
  if (!yaml) return yaml.error();
  if (!yaml.value()) return Error{path.string() + ": holds no configuration (vb_meta.config_yaml)"};
  auto cfg = config::parseConfig(**yaml, path.string() + ":vb_meta.config_yaml", path.parent_path(),
                                 {.requireFiles = false});
  if (!cfg) return cfg.error();
  auto shard = store->meta("shard");
  if (!shard) return shard.error();
  auto problems = store->problems();
  if (!problems) return problems.error();
  std::sort(problems->begin(), problems->end(), [](const Problem& a, const Problem& b) {
    return std::tie(a.space, a.index) < std::tie(b.space, b.index);
  });
  auto role = store->meta("role");
  if (!role) return role.error();
  return Part{path,
              std::move(store.value()),
              std::move(cfg.value()),
              shard.value().value_or("all"),
              role.value().value_or("trials") == "problems",
              std::move(problems.value())};
}

bool sameProblem(const Problem& a, const Problem& b) {
  return a.space == b.space && a.index == b.index && a.seed == b.seed && a.start == b.start &&
         a.goal == b.goal && a.gtMetricLength == b.gtMetricLength && a.gtPath == b.gtPath &&
         a.gtRawPath == b.gtRawPath;
}

std::string runKey(const std::string& space, int problem, int run, const std::string& planner) {
  return space + " problem " + std::to_string(problem) + " run " + std::to_string(run) + " " + planner;
}

// Each problem's bounds: its lower bound (the same in every part that has it), and the best of the
// parts' best known paths (each validated where it was found).
core::Status mergeBounds(std::vector<Part>& parts, ResultStore& out) {
  std::map<std::pair<std::string, int>, ProblemBounds> merged;
  for (Part& p : parts) {
    auto rows = p.store.bounds();
    if (!rows) return rows.error();
    for (ProblemBounds& b : rows.value()) {
      auto [it, fresh] = merged.try_emplace({b.space, b.index}, b);
      if (fresh) continue;
      ProblemBounds& m = it->second;
      if (!std::isfinite(m.lower)) {
        m.lower = b.lower;
        m.lowerMethod = b.lowerMethod;
        m.lowerSeconds = b.lowerSeconds;
      }
      if (std::isfinite(b.upper) && !(b.upper >= m.upper)) {
        m.upper = b.upper;
        m.upperSource = b.upperSource;
        m.upperPath = std::move(b.upperPath);
      }
    }
  }
  for (const auto& [key, b] : merged) {
    if (auto s = out.putBounds(b); !s) return s;
  }
  return {};
}

core::Result<MergeReport> mergeInto(std::vector<Part>& parts, const fs::path& out,
                                    const MergeOptions& options) {
  MergeReport report;
  report.parts = static_cast<int>(parts.size());
  const Part& first = parts.front();
  // One benchmark: the same config (but the output file), one problem set, each shard once.
  int shardCount = 0;
  std::map<std::string, fs::path> shardOwner;
  for (const Part& p : parts) {
    if (benchmarkYaml(p.config) != benchmarkYaml(first.config)) {
      return Error{p.path.string() + ": a part of another benchmark than " + first.path.string() + ": " +
                   firstDifference(benchmarkYaml(p.config), benchmarkYaml(first.config))};
    }
    if (p.problemsOnly != first.problemsOnly) {
      return Error{
          p.path.string() + " and " + first.path.string() +
          ": one is a problems part (--problems-only), the other a trials part; merge each kind apart"};
    }
    int k = 0, n = 0;
    char slash = 0;
    std::istringstream in(p.shard);
    if (p.shard != "all" && (!(in >> k >> slash >> n) || slash != '/')) {
      return Error{p.path.string() + ": unreadable vb_meta.shard '" + p.shard + "'"};
    }
    if (p.shard == "all") n = 1;
    if (shardCount != 0 && n != shardCount) {
      return Error{p.path.string() + ": shard " + p.shard + " of a split into " + std::to_string(n) +
                   ", but other parts split into " + std::to_string(shardCount)};
    }
    shardCount = n;
    if (auto [it, fresh] = shardOwner.emplace(p.shard, p.path); !fresh) {
      return Error{p.path.string() + " and " + it->second.string() + " both hold shard " + p.shard};
    }
  }

  auto store = ResultStore::open(out);
  if (!store) return store.error();
  // vb_meta: the first part's, for the whole benchmark.
  auto meta = parts.front().store.metaEntries();
  if (!meta) return meta.error();
  config::BenchmarkConfig merged = first.config;
  merged.resultsOutputFile = fs::absolute(out);
  for (const auto& [key, value] : meta.value()) {
    const std::string v = key == "config_yaml" ? config::toYaml(merged) : key == "shard" ? "all" : value;
    if (auto s = store->setMeta(key, v); !s) return s.error();
  }
  std::string from;
  for (const Part& p : parts) {
    if (!from.empty()) from += ' ';
    from += fs::absolute(p.path).string();
  }
  if (auto s = store->setMeta("merged_from", from); !s) return s.error();

  std::map<std::string, std::int64_t> experimentIds, plannerIds;
  std::map<std::pair<std::string, int>, std::int64_t> problemIds;
  auto experiments = parts.front().store.experiments();
  if (!experiments) return experiments.error();
  for (const ExperimentRow& row : experiments.value()) {
    auto id = store->ensureExperiment(row);
    if (!id) return id.error();
    experimentIds[row.name] = id.value();
  }
  // The union of the parts' problems; a problem in two parts must be the same problem.
  std::map<std::pair<std::string, int>, std::pair<Problem, fs::path>> problems;
  for (const Part& p : parts) {
    for (const Problem& q : p.problems) {
      auto [it, fresh] = problems.try_emplace({q.space, q.index}, q, p.path);
      if (!fresh && !sameProblem(it->second.first, q)) {
        return Error{p.path.string() + ": its " + q.space + " problem " + std::to_string(q.index) +
                     " differs from " + it->second.second.string() +
                     "'s: the parts must come from one problems database (--problems)"};
      }
    }
  }
  for (auto& [key, entry] : problems) {
    Problem& p = entry.first;
    if (!experimentIds.count(p.space))
      return Error{first.path.string() + ": problem of unknown space " + p.space};
    auto id = store->insertProblem(experimentIds[p.space], p);
    if (!id) return id.error();
    problemIds[key] = id.value();
  }
  if (auto s = mergeBounds(parts, *store); !s) return s.error();
  std::map<std::string, fs::path> runOwner;  // run key -> part
  std::map<std::int64_t, double> totalTime;  // experiment -> the slowest part's time
  for (Part& p : parts) {
    auto planners = p.store.planners();
    if (!planners) return planners.error();
    for (const PlannerRow& row : planners.value()) {
      if (plannerIds.count(row.name)) continue;
      auto id = store->ensurePlanner(row.name, row.settings);
      if (!id) return id.error();
      plannerIds[row.name] = id.value();
    }
    auto partExperiments = p.store.experiments();
    if (!partExperiments) return partExperiments.error();
    for (const ExperimentRow& row : partExperiments.value()) {
      if (!experimentIds.count(row.name)) return Error{p.path.string() + ": unknown experiment " + row.name};
      double& t = totalTime[experimentIds[row.name]];
      t = std::max(t, row.totalTime);
    }
    auto runs = p.store.runs();
    if (!runs) return runs.error();
    for (const StoredRun& r : runs.value()) {
      const RunRecord& rec = r.record;
      const std::string key = runKey(rec.space, rec.problemIndex, rec.runIndex, rec.planner);
      if (auto [it, fresh] = runOwner.emplace(key, p.path); !fresh) {
        return Error{"run " + key + " is in both " + it->second.string() + " and " + p.path.string()};
      }
      auto problem = problemIds.find({rec.space, rec.problemIndex});
      if (problem == problemIds.end() || !experimentIds.count(rec.space) || !plannerIds.count(rec.planner)) {
        return Error{p.path.string() + ": run " + key + " names no stored problem, space or planner"};
      }
      auto id = store->insertRun(experimentIds[rec.space], plannerIds[rec.planner], problem->second, rec);
      if (!id) return id.error();
      ++report.runs;
    }
  }
  for (const auto& [experiment, seconds] : totalTime) {
    if (auto s = store->setExperimentTotalTime(experiment, seconds); !s) return s.error();
  }

  // Every problem of the benchmark, by problem shard.
  std::map<int, std::vector<std::string>> missingProblems;
  for (std::size_t s = 0; s < first.config.stateSpaces.size(); ++s) {
    const std::string space(config::spaceName(first.config.stateSpaces[s]));
    for (int i = 0; i < first.config.epochs; ++i) {
      if (problems.count({space, i})) continue;
      missingProblems[problemShard(static_cast<int>(s) * first.config.epochs + i, shardCount)].push_back(
          space + " problem " + std::to_string(i));
    }
  }
  for (const auto& [shard, keys] : missingProblems) {
    const std::string name = std::to_string(shard) + "/" + std::to_string(shardCount);
    std::string line = "shard " + name +
                       (shardOwner.count(name) || shardCount == 1 ? "" : " (no part given)") + ": " +
                       std::to_string(keys.size()) + " problem(s) missing: ";
    for (std::size_t k = 0; k < keys.size() && k < 3; ++k) {
      if (k > 0) line += ", ";
      line += keys[k];
    }
    if (keys.size() > 3) line += ", ...";
    report.missing.push_back(line);
  }
  // Every run of the benchmark, by shard (none for problem parts).
  const std::vector<TrialKey> trials = first.problemsOnly ? std::vector<TrialKey>{} : allTrials(first.config);
  const std::vector<int> shardOf = assignShards(first.config, shardCount);
  report.expected = static_cast<int>(trials.size());
  std::map<int, std::vector<std::string>> missingByShard;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const TrialKey& t = trials[i];
    const std::string key = runKey(std::string(config::spaceName(t.space)), t.problem, t.run, t.planner);
    if (!runOwner.count(key)) missingByShard[shardOf[i]].push_back(key);
  }
  for (const auto& [shard, keys] : missingByShard) {
    const std::string name = std::to_string(shard) + "/" + std::to_string(shardCount);
    std::string line = "shard " + name +
                       (shardOwner.count(name) || shardCount == 1 ? "" : " (no part given)") + ": " +
                       std::to_string(keys.size()) + " run(s) missing: ";
    for (std::size_t k = 0; k < keys.size() && k < 3; ++k) {
      if (k > 0) line += ", ";
      line += keys[k];
    }
    if (keys.size() > 3) line += ", ...";
    report.missing.push_back(line);
  }
  if (!report.missing.empty() && !options.allowPartial) {
    std::string text = "merge: " + std::to_string(report.expected - report.runs) + " of " +
                       std::to_string(report.expected) + " runs" +
                       (missingProblems.empty() ? std::string() : std::string(" and some problems")) +
                       " are missing (--allow-partial merges anyway):";
    for (const std::string& l : report.missing) text += "\n  " + l;
    return Error{text};
  }
  // One self-contained file: no WAL beside it.
  if (auto s = store->exec("PRAGMA wal_checkpoint(TRUNCATE); PRAGMA journal_mode=DELETE;"); !s)
    return s.error();
  return report;
}

}  // namespace

core::Result<MergeReport> mergeDatabases(const std::vector<fs::path>& partPaths, const fs::path& out,
                                         const MergeOptions& options) {
  if (partPaths.empty()) return Error{"merge: give the part databases to merge"};
  std::error_code ec;
  if (fs::exists(out, ec))
    return Error{out.string() + ": exists; merge writes a new database (remove it first)"};
  std::vector<Part> parts;
  std::set<fs::path> seen;
  for (const fs::path& path : partPaths) {
    if (!fs::is_regular_file(path, ec)) return Error{path.string() + ": no such database"};
    if (!seen.insert(fs::weakly_canonical(path, ec)).second) return Error{path.string() + ": given twice"};
    auto part = openPart(path);
    if (!part) return part.error();
    parts.push_back(std::move(part.value()));
  }
  auto report = mergeInto(parts, out, options);
  if (!report) {
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(out.string() + suffix, ec);
  }
  return report;
}

}  // namespace voxbench::bench
