// voxbench::config's reader: parseConfig() and loadConfig() check a YAML config against the
// schema, collecting every error with its line; the writer, toYaml(), is in config_writer.cpp.
#include "voxbench/config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <exception>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>
#include <utility>

#include "config_keys.hpp"
#include "voxbench/config/planner_names.hpp"
#include "voxbench/config/yaml_guard.hpp"
#include "yaml_reader.hpp"

namespace voxbench::config {
namespace {

namespace fs = std::filesystem;
using detail::BoundKey;
using detail::Diagnostics;
using detail::Entry;
using detail::kBoundKeys;
using detail::MapReader;

// ---- the schema ----

// Every top-level key, in the order toYaml() (config_writer.cpp) writes them (the paper's first).
const std::vector<std::string_view> kTopLevelKeys = {"planner_timeout",
                                                     "interpolation_parameter",
                                                     "octomap_voxel_size",
                                                     "selected_state_space",
                                                     "state_spaces",
                                                     "selected_planners",
                                                     "min_turning_radius",
                                                     "state_space_boundries",
                                                     "state_space_bounds",
                                                     "robot_body_dimens",
                                                     "goal_tolerance",
                                                     "min_euclidean_dist_start_to_goal",
                                                     "epochs",
                                                     "batch_size",
                                                     "max_memory",
                                                     "results_output_file",
                                                     "octomap_topic",
                                                     "visualize_a_sample_benchmark",
                                                     "sample_benchmark_plans_topic",
                                                     "octomap_file",
                                                     "seed",
                                                     "robot_z",
                                                     "solvability_check",
                                                     "ground_truth",
                                                     "motion_check_resolution",
                                                     "planner_params",
                                                     "parallel_instances",
                                                     "collision_checker",
                                                     "isolation",
                                                     "isolation_grace",
                                                     "max_problem_attempts",
                                                     "max_sample_attempts",
                                                     "map_repair",
                                                     "allow_outside_map",
                                                     "ground_model",
                                                     "terrain"};

// The paper's ROS-only keys: accepted so its listing loads unchanged, otherwise ignored.
constexpr std::array<std::string_view, 3> kIgnoredKeys = {"octomap_topic", "visualize_a_sample_benchmark",
                                                          "sample_benchmark_plans_topic"};

constexpr std::array<std::string_view, 4> kSpaceNames = {"SE2", "SE3", "DUBINS", "REEDS"};

constexpr std::string_view kPositiveSeconds = "a positive number of seconds";
constexpr std::string_view kNonNegativeSeconds = "a non-negative number of seconds";
constexpr std::string_view kPositiveMetres = "a positive number of metres";
constexpr std::string_view kNonNegativeMetres = "a non-negative number of metres";
constexpr std::string_view kIntAtLeastOne = "an integer >= 1";

bool positive(double v) {
  return v > 0.0;
}
bool nonNegative(double v) {
  return v >= 0.0;
}
bool belowRightAngle(double degrees) {
  return degrees > 0.0 && degrees < 90.0;
}
bool anyNumber(double /*v*/) {
  return true;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string spaceList() {
  return detail::joinNames(std::vector<std::string>(kSpaceNames.begin(), kSpaceNames.end()));
}

std::string plannerList() {
  return detail::joinNames(plannerNames()) + " (aliases such as RRT*, PRM*, FMT* and APS work too)";
}

// An absolute base folder: `baseDir` made absolute, or the working directory when empty.
fs::path absoluteBase(const fs::path& baseDir) {
  std::error_code ec;
  fs::path base = baseDir.empty() ? fs::current_path(ec) : fs::absolute(baseDir, ec);
  if (ec) base = baseDir;
  return base.lexically_normal();
}

fs::path resolvePath(const fs::path& base, const std::string& text) {
  const fs::path p(text);
  return (p.is_absolute() ? p : base / p).lexically_normal();
}

// ---- the reader ----

class ConfigReader {
 public:
  ConfigReader(Diagnostics& diag, fs::path baseDir, bool requireFiles)
      : diag_(diag), base_(std::move(baseDir)), requireFiles_(requireFiles) {}

  void read(const YAML::Node& root, BenchmarkConfig& c) {
    MapReader top(root, "", 1, diag_);

    number(
        top, "planner_timeout", c.plannerTimeout, [](double v) { return v > 0 && v <= 86400; },
        "a positive number of seconds, at most 86400 (one day)");
    integer(top, "interpolation_parameter", c.interpolationParameter, 2, "an integer from 2 to 100000",
            100000);
    number(
        top, "octomap_voxel_size", c.octomapVoxelSize, [](double v) { return v >= 0 && v <= 100; },
        "a number of metres from 0 (the map's resolution) to 100");
    readSpaces(top, c);
    readPlanners(top, c);
    number(top, "min_turning_radius", c.minTurningRadius, positive, kPositiveMetres);
    readBounds(top, c);
    readBody(top, c);
    number(top, "goal_tolerance", c.goalTolerance, nonNegative, kNonNegativeMetres);
    number(top, "min_euclidean_dist_start_to_goal", c.minStartGoalDistance, nonNegative, kNonNegativeMetres);
    integer(top, "epochs", c.epochs, 1, "an integer from 1 to 100000", 100000);
    integer(top, "batch_size", c.batchSize, 1, "an integer from 1 to 100000", 100000);
    number(
        top, "max_memory", c.maxMemoryMb, [](double v) { return v >= 64 && v <= 1048576; },
        "a number of megabytes from 64 to 1048576 (1 TiB): the memory each run may add");
    c.resultsOutputFile = resolvePath(base_, c.resultsOutputFile.string());
    if (auto e = top.take("results_output_file")) {
      if (auto s = detail::readString(diag_, *e, "a file path")) {
        c.resultsOutputFile = resolvePath(base_, *s);
      }
    }
    for (const auto key : kIgnoredKeys) top.ignore(key);

    readMapFile(top, c);
    if (auto e = top.take("seed")) {
      if (auto v = detail::readUint64(diag_, *e, "a non-negative integer (uint64)")) c.seed = *v;
    }
    number(top, "robot_z", c.robotZ, anyNumber, "a number of metres");
    plannerTime(top, "solvability_check", c.solvability);
    readGroundTruth(top, c.groundTruth);
    number(top, "motion_check_resolution", c.motionCheckResolution, nonNegative,
           "a positive number of metres (or 0 for the map's resolution)");
    readPlannerParams(top, c);
    integer(top, "parallel_instances", c.parallelInstances, 1, kIntAtLeastOne);
    choice(top, "collision_checker", {"fcl", "voxel"}, [&](const std::string& v) { c.collisionChecker = v; });
    choice(top, "isolation", {"process", "none"}, [&](const std::string& v) {
      c.isolation = v == "process" ? Isolation::Process : Isolation::None;
    });
    number(top, "isolation_grace", c.killGrace, nonNegative, kNonNegativeSeconds);
    integer(top, "max_problem_attempts", c.maxProblemAttempts, 1, kIntAtLeastOne);
    integer(top, "max_sample_attempts", c.maxSampleAttempts, 1, kIntAtLeastOne);
    choice(top, "map_repair", {"none", "update_inner_occupancy"},
           [&](const std::string& v) { c.repairInnerNodes = v == "update_inner_occupancy"; });
    choice(top, "allow_outside_map", {"true", "false"},
           [&](const std::string& v) { c.allowOutsideMap = v == "true"; });
    choice(top, "ground_model", {"fixed_z", "terrain"}, [&](const std::string& v) {
      c.groundModel = v == "terrain" ? GroundModel::Terrain : GroundModel::FixedZ;
    });
    readTerrain(top, c);

    top.finish(kTopLevelKeys, false);
  }

 private:
  void number(MapReader& m, std::string_view key, double& out, bool (*valid)(double),
              std::string_view expected) {
    if (auto e = m.take(key)) {
      if (auto v = detail::readDouble(diag_, *e, valid, expected)) out = *v;
    }
  }

  void integer(MapReader& m, std::string_view key, int& out, int minimum, std::string_view expected,
               int maximum = std::numeric_limits<int>::max()) {
    if (auto e = m.take(key)) {
      if (auto v = detail::readInt(diag_, *e, minimum, expected)) {
        if (*v <= maximum) {
          out = *v;
        } else {
          detail::reportExpected(diag_, *e, expected);
        }
      }
    }
  }

  template <typename Store>
  void choice(MapReader& m, std::string_view key, const std::vector<std::string>& options, Store store) {
    auto e = m.take(key);
    if (!e) return;
    const std::string expected = "one of " + detail::joinNames(options);
    if (e->value.IsScalar()) {
      const std::string v = lower(e->value.Scalar());
      if (std::find(options.begin(), options.end(), v) != options.end()) {
        store(v);
        return;
      }
    }
    detail::reportExpected(diag_, *e, expected);
  }

  void missing(int line, const std::string& path, std::string_view expected) {
    diag_.add(line, path, "missing required key; expected " + std::string(expected));
  }

  // Reports `a` and `b` given together; returns the entry to use (the first), if any.
  std::optional<Entry> eitherKey(MapReader& m, std::string_view a, std::string_view b) {
    auto ea = m.take(a);
    auto eb = m.take(b);
    if (ea && eb) {
      const Entry& later = ea->line > eb->line ? *ea : *eb;
      const Entry& earlier = ea->line > eb->line ? *eb : *ea;
      diag_.add(later.line, later.path,
                "cannot be combined with " + earlier.path + " (line " + std::to_string(earlier.line) +
                    "); give only one of " + std::string(a) + " and " + std::string(b));
      return std::nullopt;
    }
    return ea ? ea : eb;
  }

  // A planner name through canonicalPlannerName(); reports unknown names with the valid ones.
  std::optional<std::string> plannerName(int line, const std::string& path, const YAML::Node& node) {
    if (!node.IsScalar()) {
      detail::reportExpected(diag_, line, path, node, "a planner name: one of " + plannerList());
      return std::nullopt;
    }
    if (auto canonical = canonicalPlannerName(node.Scalar())) return canonical;
    diag_.add(line, path, "unknown planner \"" + node.Scalar() + "\"; expected one of " + plannerList());
    return std::nullopt;
  }

  std::optional<SpaceType> spaceType(int line, const std::string& path, const YAML::Node& node,
                                     std::string_view hint) {
    if (node.IsScalar()) {
      if (auto s = parseSpaceName(node.Scalar())) return s;
      diag_.add(line, path, "unknown state space \"" + node.Scalar() + "\"; expected one of " + spaceList());
      return std::nullopt;
    }
    detail::reportExpected(diag_, line, path, node, "one of " + spaceList() + std::string(hint));
    return std::nullopt;
  }

  void readSpaces(MapReader& top, BenchmarkConfig& c) {
    auto e = eitherKey(top, "selected_state_space", "state_spaces");
    if (!e) return;
    if (e->key == "selected_state_space") {
      if (auto s = spaceType(e->line, e->path, e->value, " (use state_spaces: for a list)")) {
        c.stateSpaces = {*s};
      }
      return;
    }
    if (!e->value.IsSequence() || e->value.size() == 0) {
      detail::reportExpected(diag_, *e, "a non-empty list of state spaces (" + spaceList() + ")");
      return;
    }
    std::vector<SpaceType> spaces;
    std::vector<int> lines;            // of each accepted item
    std::vector<std::size_t> indices;  // of each accepted item in the YAML list
    bool ok = true;
    for (std::size_t i = 0; i < e->value.size(); ++i) {
      const YAML::Node item = e->value[i];
      const int line = detail::lineOf(item, e->line);
      const std::string path = e->path + "[" + std::to_string(i) + "]";
      auto s = spaceType(line, path, item, "");
      if (!s) {
        ok = false;
        continue;
      }
      if (auto it = std::find(spaces.begin(), spaces.end(), *s); it != spaces.end()) {
        const auto first = static_cast<std::size_t>(it - spaces.begin());
        diag_.add(line, path,
                  "duplicate state space " + std::string(spaceName(*s)) + " (already listed as " + e->path +
                      "[" + std::to_string(indices[first]) + "], line " + std::to_string(lines[first]) + ")");
        ok = false;
        continue;
      }
      spaces.push_back(*s);
      lines.push_back(line);
      indices.push_back(i);
    }
    if (ok) c.stateSpaces = std::move(spaces);
  }

  void readPlanners(MapReader& top, BenchmarkConfig& c) {
    auto e = top.take("selected_planners");
    const std::string expected = "a non-empty list of planners: " + plannerList();
    if (!e) {
      missing(1, "selected_planners", expected);
      return;
    }
    if (!e->value.IsSequence() || e->value.size() == 0) {
      detail::reportExpected(diag_, *e, expected);
      return;
    }
    std::vector<std::string> planners;
    std::vector<int> lines;            // of each accepted item
    std::vector<std::size_t> indices;  // of each accepted item in the YAML list
    for (std::size_t i = 0; i < e->value.size(); ++i) {
      const YAML::Node item = e->value[i];
      const int line = detail::lineOf(item, e->line);
      const std::string path = e->path + "[" + std::to_string(i) + "]";
      auto name = plannerName(line, path, item);
      if (!name) continue;
      if (auto it = std::find(planners.begin(), planners.end(), *name); it != planners.end()) {
        const auto first = static_cast<std::size_t>(it - planners.begin());
        diag_.add(line, path,
                  "duplicate planner " + *name + " (already listed as " + e->path + "[" +
                      std::to_string(indices[first]) + "], line " + std::to_string(lines[first]) + ")");
        continue;
      }
      planners.push_back(*name);
      lines.push_back(line);
      indices.push_back(i);
    }
    c.selectedPlanners = std::move(planners);
  }

  void readBounds(MapReader& top, BenchmarkConfig& c) {
    auto e = eitherKey(top, "state_space_boundries", "state_space_bounds");
    if (!e) return;
    std::vector<std::string_view> names;
    for (const auto& k : kBoundKeys) names.push_back(k.name);
    if (!e->value.IsMap()) {
      std::vector<std::string> list(names.begin(), names.end());
      detail::reportExpected(diag_, *e, "a map with " + detail::joinNames(list));
      return;
    }
    MapReader m(e->value, e->path, e->line, diag_);
    Bounds b = c.bounds;
    std::array<std::optional<Entry>, kBoundKeys.size()> entries;
    bool complete = true;
    for (std::size_t i = 0; i < kBoundKeys.size(); ++i) {
      const BoundKey& k = kBoundKeys[i];
      const bool yaw = k.name.ends_with("yaw");
      const std::string_view expected = yaw ? "a number of radians" : "a number of metres";
      entries[i] = m.take(k.name);
      if (!entries[i]) {
        missing(e->line, m.childPath(k.name), expected);
        complete = false;
        continue;
      }
      if (auto v = detail::readDouble(diag_, *entries[i], anyNumber, expected)) {
        b.*k.field = *v;
      } else {
        complete = false;
      }
    }
    m.finish(names, true);
    if (!complete) return;
    bool ordered = true;
    for (std::size_t i = 0; i < kBoundKeys.size(); i += 2) {
      const BoundKey& lo = kBoundKeys[i];
      const BoundKey& hi = kBoundKeys[i + 1];
      // x and y must span an area: OMPL's motion checks need a positive extent.
      const bool strict = lo.name == "minx" || lo.name == "miny";
      if (b.*lo.field > b.*hi.field || (strict && b.*lo.field == b.*hi.field)) {
        const Entry& el = *entries[i];
        const Entry& eh = *entries[i + 1];
        const char* op = b.*lo.field == b.*hi.field ? " == " : " > ";
        diag_.add(el.line, el.path,
                  "expected " + std::string(lo.name) + (strict ? " < " : " <= ") + std::string(hi.name) +
                      ", got " + std::string(lo.name) + " " + el.value.Scalar() + op + std::string(hi.name) +
                      " " + eh.value.Scalar() + " (line " + std::to_string(eh.line) + ")");
        ordered = false;
      }
    }
    if (ordered) c.bounds = b;
  }

  void readBody(MapReader& top, BenchmarkConfig& c) {
    auto e = top.take("robot_body_dimens");
    if (!e) return;
    const std::vector<std::string_view> names = {"x", "y", "z"};
    if (!e->value.IsMap()) {
      detail::reportExpected(diag_, *e, "a map with x, y, z (the robot box's full extents, m)");
      return;
    }
    MapReader m(e->value, e->path, e->line, diag_);
    core::BoxSize body = c.robotBody;
    double core::BoxSize::*fields[] = {&core::BoxSize::x, &core::BoxSize::y, &core::BoxSize::z};
    bool ok = true;
    for (std::size_t i = 0; i < names.size(); ++i) {
      auto sub = m.take(names[i]);
      if (!sub) {
        missing(e->line, m.childPath(names[i]), kPositiveMetres);
        ok = false;
      } else if (auto v = detail::readDouble(
                     diag_, *sub, [](double d) { return d > 0 && d <= 100; },
                     "a positive number of metres, at most 100 (a ground robot's box)")) {
        body.*fields[i] = *v;
      } else {
        ok = false;
      }
    }
    m.finish(names, true);
    if (ok) c.robotBody = body;
  }

  void readTerrain(MapReader& top, BenchmarkConfig& c) {
    auto e = top.take("terrain");
    if (!e) return;
    const std::vector<std::string_view> names = {"clearance", "max_slope", "max_step", "ground_band"};
    if (!e->value.IsMap()) {
      detail::reportExpected(diag_, *e,
                             "a map with clearance, max_slope (degrees), max_step, ground_band (m)");
      return;
    }
    MapReader m(e->value, e->path, e->line, diag_);
    number(m, "clearance", c.terrain.clearance, positive, kPositiveMetres);
    number(m, "max_slope", c.terrain.maxSlope, belowRightAngle, "a number of degrees in (0, 90)");
    number(m, "max_step", c.terrain.maxStep, positive, kPositiveMetres);
    number(m, "ground_band", c.terrain.groundBand, positive, kPositiveMetres);
    m.finish(names, true);
  }

  void plannerTime(MapReader& top, std::string_view key, PlannerTime& out) {
    auto e = top.take(key);
    if (!e) return;
    if (!e->value.IsMap()) {
      detail::reportExpected(diag_, *e, "a map with planner, time (s) and optionally params");
      return;
    }
    MapReader m(e->value, e->path, e->line, diag_);
    plannerTimeKeys(m, out);
    m.finish({"planner", "time", "params"}, true);
  }

  // planner, time and params of a problem-making planner's map.
  void plannerTimeKeys(MapReader& m, PlannerTime& out) {
    if (auto p = m.take("planner")) {
      if (auto name = plannerName(p->line, p->path, p->value)) out.planner = *name;
    }
    number(m, "time", out.time, positive, kPositiveSeconds);
    if (auto p = m.take("params")) {
      if (!p->value.IsMap()) {
        detail::reportExpected(diag_, *p, "a map of parameter: value");
      } else {
        MapReader params(p->value, p->path, p->line, diag_);
        out.params = readOverrides(params);
      }
    }
  }

  // ground_truth: {method, planner, time, runs, params}. Without method, a map that names a
  // planner or params is today's `planner` method (configs written before methods keep their meaning).
  void readGroundTruth(MapReader& top, GroundTruth& out) {
    auto e = top.take("ground_truth");
    if (!e) return;
    if (!e->value.IsMap()) {
      detail::reportExpected(diag_, *e,
                             "a map with method (planner or shortcut), time (s) and optionally "
                             "planner, runs, checker and params");
      return;
    }
    MapReader m(e->value, e->path, e->line, diag_);
    GroundTruthMethod method =
        e->value["planner"] || e->value["params"] ? GroundTruthMethod::Planner : GroundTruthMethod::Shortcut;
    choice(m, "method", {"planner", "shortcut"}, [&](const std::string& v) {
      method = v == "planner" ? GroundTruthMethod::Planner : GroundTruthMethod::Shortcut;
    });
    out = defaultGroundTruth(method);
    plannerTimeKeys(m, out);
    choice(m, "checker", {"fcl", "voxel"}, [&](const std::string& v) { out.checker = v; });
    if (auto r = m.take("runs")) {
      if (method != GroundTruthMethod::Shortcut) {
        diag_.add(r->line, r->path, "runs applies only to method: shortcut (method: planner is one run)");
      } else if (auto v = detail::readInt(diag_, *r, 1, "an integer from 1 to 1000")) {
        if (*v <= 1000) {
          out.runs = *v;
        } else {
          detail::reportExpected(diag_, *r, "an integer from 1 to 1000");
        }
      }
    }
    m.finish({"method", "planner", "time", "runs", "checker", "params"}, true);
  }

  void readPlannerParams(MapReader& top, BenchmarkConfig& c) {
    auto e = top.take("planner_params");
    if (!e) return;
    if (!e->value.IsMap()) {
      detail::reportExpected(diag_, *e, "a map of planner: {parameter: value}");
      return;
    }
    MapReader planners(e->value, e->path, e->line, diag_);
    std::map<std::string, int> firstLine;  // canonical name -> line of its entry
    for (const Entry& p : planners.takeAll()) {
      auto canonical = canonicalPlannerName(p.key);
      if (!canonical) {
        diag_.add(p.line, p.path, "unknown planner \"" + p.key + "\"; expected one of " + plannerList());
        continue;
      }
      if (auto it = firstLine.find(*canonical); it != firstLine.end()) {
        diag_.add(p.line, p.path,
                  "duplicate planner " + *canonical + " (already given at line " +
                      std::to_string(it->second) + ")");
        continue;
      }
      firstLine[*canonical] = p.line;
      if (!p.value.IsMap()) {
        detail::reportExpected(diag_, p, "a map of parameter: value");
        continue;
      }
      MapReader params(p.value, p.path, p.line, diag_);
      c.plannerParams[*canonical] = readOverrides(params);
    }
  }

  std::vector<ParamOverride> readOverrides(MapReader& params) {
    std::vector<ParamOverride> overrides;
    for (const Entry& param : params.takeAll()) {
      if (auto v = detail::readString(diag_, param, "a scalar parameter value")) {
        overrides.push_back({param.key, *v, param.line});
      }
    }
    return overrides;
  }

  void readMapFile(MapReader& top, BenchmarkConfig& c) {
    constexpr std::string_view kExpected = "the path of an OctoMap file (.bt or .ot)";
    auto e = top.take("octomap_file");
    if (!e) {
      missing(1, "octomap_file", kExpected);
      return;
    }
    auto s = detail::readString(diag_, *e, kExpected);
    if (!s) return;
    const fs::path p = resolvePath(base_, *s);
    std::error_code ec;
    if (!requireFiles_) {
      // read back from a database: the file may have moved; whoever loads it reports that
    } else if (!fs::exists(p, ec)) {
      diag_.add(e->line, e->path, "map file not found: " + p.string());
    } else if (fs::is_directory(p, ec)) {
      diag_.add(e->line, e->path, "expected " + std::string(kExpected) + ", got the folder " + p.string());
    }
    c.octomapFile = p;
  }

  Diagnostics& diag_;
  fs::path base_;
  bool requireFiles_ = true;
};

}  // namespace

std::string_view spaceName(SpaceType s) noexcept {
  switch (s) {
    case SpaceType::SE2:
      return "SE2";
    case SpaceType::SE3:
      return "SE3";
    case SpaceType::Dubins:
      return "DUBINS";
    case SpaceType::Reeds:
      return "REEDS";
  }
  return "?";
}

std::string_view groundTruthMethodName(GroundTruthMethod m) noexcept {
  return m == GroundTruthMethod::Planner ? "planner" : "shortcut";
}

GroundTruth defaultGroundTruth(GroundTruthMethod m) {
  GroundTruth gt;
  gt.method = m;
  if (m == GroundTruthMethod::Planner) {
    gt.planner = "RRTstar";
    gt.time = 500.0;
  } else {
    gt.planner = "InformedRRTstar";
    gt.time = 30.0;
    gt.runs = 3;
  }
  return gt;
}

std::optional<SpaceType> parseSpaceName(std::string_view name) {
  const std::string key = lower(name);
  for (const SpaceType s : {SpaceType::SE2, SpaceType::SE3, SpaceType::Dubins, SpaceType::Reeds}) {
    if (lower(spaceName(s)) == key) return s;
  }
  return std::nullopt;
}

core::Result<BenchmarkConfig> parseConfig(std::string_view yamlText, const std::string& sourceName,
                                          const std::filesystem::path& baseDir, ParseOptions options) {
  Diagnostics diag(sourceName);
  BenchmarkConfig config;
  try {
    if (const auto refusal = refuseUnreadableYaml(yamlText)) {
      diag.addRaw(std::max(1, refusal->line),
                  sourceName + (refusal->line > 0 ? ":" + std::to_string(refusal->line) : "") +
                      ": malformed YAML: " + refusal->message);
    } else {
      const std::vector<YAML::Node> docs = YAML::LoadAll(std::string(yamlText));
      const YAML::Node root = docs.empty() ? YAML::Node() : docs.front();
      if (docs.size() > 1) {
        diag.add(detail::lineOf(docs[1]), "",
                 "expected a single YAML document, got " + std::to_string(docs.size()));
      }
      if (root.IsMap() || root.IsNull()) {
        ConfigReader(diag, absoluteBase(baseDir), options.requireFiles).read(root, config);
      } else {
        detail::reportExpected(diag, detail::lineOf(root), "", root,
                               "a map of configuration keys at the top level");
      }
    }
  } catch (const YAML::Exception& e) {
    // ParserException (malformed YAML) and anything else yaml-cpp throws.
    const std::string where = e.mark.is_null() ? sourceName + ":1"
                                               : sourceName + ":" + std::to_string(e.mark.line + 1) + ":" +
                                                     std::to_string(e.mark.column + 1);
    diag.addRaw(e.mark.is_null() ? 1 : e.mark.line + 1, where + ": malformed YAML: " + e.msg);
  } catch (const std::exception& e) {
    diag.add(1, "", std::string("unexpected error while reading the configuration: ") + e.what());
  }
  if (diag.empty()) return config;
  std::vector<std::string> lines = diag.lines();
  const std::size_t n = lines.size();
  return core::Error{
      sourceName + ": " + std::to_string(n) + (n == 1 ? " error" : " errors") + " in the configuration",
      std::move(lines)};
}

core::Result<BenchmarkConfig> loadConfig(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  fs::path absolute = fs::absolute(path, ec);
  if (ec) absolute = path;
  absolute = absolute.lexically_normal();
  if (!fs::exists(path, ec)) {
    return core::Error{name + ": config file not found (looked for " + absolute.string() + ")"};
  }
  if (fs::is_directory(path, ec)) {
    return core::Error{name + ": is a folder, expected a YAML config file"};
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in.good() && !in.eof()) return core::Error{name + ": cannot read the config file"};
  auto result = parseConfig(text.str(), name, absolute.parent_path());
  if (result) result->sourceFile = absolute;
  return result;
}

bool sameSettings(const BenchmarkConfig& a, const BenchmarkConfig& b) {
  auto settingsOnly = [](BenchmarkConfig c) {
    c.sourceFile.clear();
    for (auto& [planner, params] : c.plannerParams) {
      for (auto& p : params) p.line = 0;
    }
    for (auto* params : {&c.solvability.params, &c.groundTruth.params}) {
      for (auto& p : *params) p.line = 0;
    }
    return c;
  };
  return settingsOnly(a) == settingsOnly(b);
}

}  // namespace voxbench::config
