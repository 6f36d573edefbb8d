#include "voxbench/bench/export.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "voxbench/bench/run_columns.hpp"

namespace voxbench::bench {
namespace fs = std::filesystem;

namespace {

// The shortest text that reads back as the same double.
std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string fmtValue(const std::optional<double>& v, const std::string& type) {
  if (!v) return "";  // the parser stores an empty value as NULL
  if (type == "REAL") return shortest(*v);
  return std::to_string(static_cast<long long>(*v));
}

// Writes `text` to `path` through a temporary file and a rename: no half-written file remains.
core::Status writeAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      return core::Error{path.string() + ": cannot write (check that the folder exists and is writable)"};
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      return core::Error{path.string() + ": write failed"};
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return core::Error{path.string() + ": cannot rename the temporary file: " + ec.message()};
  }
  return {};
}

// One experiment in OMPL's log format (tools/benchmark/Benchmark.cpp, saveResultsToStream).
std::string omplLog(const ExperimentRow& e, const std::vector<StoredRun>& runs,
                    const std::vector<PlannerRow>& planners) {
  std::ostringstream o;
  // e.version is "OMPL 1.5.2"; the log's first line is "OMPL version 1.5.2".
  const auto gap = e.version.find(' ');
  o << (gap == std::string::npos ? std::string("OMPL") : e.version.substr(0, gap)) << " version "
    << (gap == std::string::npos ? e.version : e.version.substr(gap + 1)) << "\n";
  o << "Experiment " << e.name << "\n";
  o << "0 experiment properties\n";
  o << "Running on " << (e.hostname.empty() ? "unknown" : e.hostname) << "\n";
  o << "Starting at " << e.date << "\n";
  o << "<<<|\n" << e.setup << (e.setup.empty() || e.setup.back() == '\n' ? "" : "\n") << "|>>>\n";
  o << "<<<|\n" << e.cpuinfo << "\n|>>>\n";
  o << e.seed << " is the random seed\n";
  o << shortest(e.timeLimit) << " seconds per run\n";
  o << shortest(e.memoryLimit) << " MB per run\n";
  o << e.runCount << " runs per planner\n";
  o << shortest(e.totalTime) << " seconds spent to collect the data\n";
  o << "1 enum type\n";
  o << "status";
  // OMPL's status enum; voxbench's out-of-memory is exported as Crash, the nearest OMPL value.
  for (int v = 0; v <= static_cast<int>(RunStatus::Abort); ++v)
    o << "|" << statusName(static_cast<RunStatus>(v));
  o << "\n";

  std::vector<const RunColumn*> cols;
  for (const RunColumn& c : runColumns()) cols.push_back(&c);

  std::vector<const PlannerRow*> used;
  for (const PlannerRow& p : planners) {
    for (const auto& r : runs) {
      if (r.plannerId == p.id) {
        used.push_back(&p);
        break;
      }
    }
  }
  o << used.size() << " planners\n";
  for (const PlannerRow* planner : used) {
    const std::int64_t pid = planner->id;
    o << planner->name << "\n";
    // Common properties: the planner's parameters, "name TYPE = value".
    std::vector<std::string> lines;
    std::istringstream in(planner->settings);
    std::string line;
    while (std::getline(in, line)) {
      const auto eq = line.find(" = ");
      if (eq == std::string::npos) continue;
      lines.push_back(line.substr(0, eq) + " VARCHAR(128) = " + line.substr(eq + 3));
    }
    o << lines.size() << " common properties\n";
    for (const auto& l : lines) o << l << "\n";
    o << cols.size() << " properties for each run\n";
    for (const RunColumn* c : cols) o << c->omplName << " " << c->type << "\n";
    std::vector<const StoredRun*> mine;
    for (const auto& r : runs) {
      if (r.plannerId == pid) mine.push_back(&r);
    }
    o << mine.size() << " runs\n";
    for (const StoredRun* r : mine) {
      RunRecord rec = r->record;
      if (rec.status == RunStatus::OutOfMemory) rec.status = RunStatus::Crash;
      for (const RunColumn* c : cols) o << fmtValue(c->value(rec), c->type) << "; ";
      o << "\n";
    }
    o << "2 progress properties for each run\n";
    o << "time REAL\n";
    o << "best cost REAL\n";
    o << mine.size() << " runs\n";
    for (const StoredRun* r : mine) {
      for (const ProgressPoint& p : r->record.progress)
        o << shortest(p.time) << "," << shortest(p.bestCost) << ",;";
      o << "\n";
    }
    o << ".\n";
  }
  return o.str();
}

std::string csvEscape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

core::Result<std::vector<fs::path>> exportOmplLog(ResultStore& store, const fs::path& path) {
  auto exps = store.experiments();
  if (!exps) return exps.error();
  if (exps->empty()) return core::Error{store.path().string() + ": no experiments to export"};
  auto planners = store.planners();
  if (!planners) return planners.error();
  auto runs = store.runs();
  if (!runs) return runs.error();
  std::vector<fs::path> written;
  for (const ExperimentRow& e : exps.value()) {
    std::vector<StoredRun> mine;
    for (const auto& r : runs.value()) {
      if (r.experimentId == e.id) mine.push_back(r);
    }
    fs::path target = path;
    if (exps->size() > 1)
      target = path.parent_path() / (path.stem().string() + "." + e.name + path.extension().string());
    if (auto s = writeAtomically(target, omplLog(e, mine, planners.value())); !s) return s.error();
    written.push_back(target);
  }
  return written;
}

core::Status exportCsv(ResultStore& store, const fs::path& path) {
  auto runs = store.runs();
  if (!runs) return runs.error();
  auto problems = store.problems();
  if (!problems) return problems.error();
  auto bounds = store.bounds();
  if (!bounds) return bounds.error();
  std::map<std::int64_t, const Problem*> gt;
  for (const auto& p : problems.value()) gt[p.id] = &p;
  std::map<std::pair<std::string, int>, const ProblemBounds*> bound;
  for (const auto& b : bounds.value()) bound[{b.space, b.index}] = &b;
  auto real = [](double v) { return std::isfinite(v) ? shortest(v) : std::string(); };
  std::ostringstream o;
  o << "space,planner,seed";
  for (const RunColumn& c : runColumns()) o << "," << c.column();
  o << ",failure,ground_truth_metres,reference_degraded,lower_bound_metres,best_known_metres,gap,"
       "normalized_length_best\n";
  for (const StoredRun& r : runs.value()) {
    o << csvEscape(r.record.space) << "," << csvEscape(r.record.planner) << "," << r.record.seed;
    for (const RunColumn& c : runColumns()) o << "," << fmtValue(c.value(r.record), c.type);
    o << "," << csvEscape(r.record.failure) << ",";
    auto it = gt.find(r.problemId);
    if (it != gt.end()) o << shortest(it->second->gtMetricLength) << "," << (it->second->gtDegraded ? 1 : 0);
    o << ",";
    if (it != gt.end()) {
      auto b = bound.find({it->second->space, it->second->index});
      if (b != bound.end()) {
        const double best = r.record.exact && b->second->upper > 0
                                ? 100.0 * r.record.metricLength / b->second->upper
                                : std::numeric_limits<double>::quiet_NaN();
        o << real(b->second->lower) << "," << real(b->second->upper) << "," << real(b->second->gap()) << ","
          << real(best);
      } else {
        o << ",,";
      }
    } else {
      o << ",,";
    }
    o << "\n";
  }
  return writeAtomically(path, o.str());
}

}  // namespace voxbench::bench
