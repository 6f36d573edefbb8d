#include "voxbench/bench/records.hpp"

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

namespace voxbench::bench {
using nlohmann::json;

std::string_view statusName(RunStatus s) noexcept {
  switch (s) {
    case RunStatus::Unknown:
      return "Unknown status";
    case RunStatus::InvalidStart:
      return "Invalid start";
    case RunStatus::InvalidGoal:
      return "Invalid goal";
    case RunStatus::UnrecognizedGoalType:
      return "Unrecognized goal type";
    case RunStatus::Timeout:
      return "Timeout";
    case RunStatus::ApproximateSolution:
      return "Approximate solution";
    case RunStatus::ExactSolution:
      return "Exact solution";
    case RunStatus::Crash:
      return "Crash";
    case RunStatus::Abort:
      return "Abort";
    case RunStatus::OutOfMemory:
      return "Out of memory";
  }
  return "Unknown status";
}

namespace {
// JSON has no NaN/inf: store them as null.
json num(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}
double getNum(const json& j, const char* key) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::numeric_limits<double>::quiet_NaN();
  return it->get<double>();
}
json poseJson(const core::Pose& p) {
  return json::array({p.x, p.y, p.z, p.roll, p.pitch, p.yaw});
}
core::Pose poseFrom(const json& a) {
  return {a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>(),
          a.at(3).get<double>(), a.at(4).get<double>(), a.at(5).get<double>()};
}
}  // namespace

std::string posesToJson(const std::vector<core::Pose>& poses) {
  json a = json::array();
  for (const auto& p : poses) a.push_back(poseJson(p));
  return a.dump();
}

core::Result<std::vector<core::Pose>> posesFromJson(std::string_view text) {
  try {
    const json a = json::parse(text);
    std::vector<core::Pose> out;
    out.reserve(a.size());
    for (const auto& p : a) out.push_back(poseFrom(p));
    return out;
  } catch (const std::exception& e) {
    return core::Error{std::string("corrupt path record: ") + e.what()};
  }
}

std::string toJson(const RunRecord& r) {
  json j;
  j["planner"] = r.planner;
  j["space"] = r.space;
  j["problem"] = r.problemIndex;
  j["run"] = r.runIndex;
  j["seed"] = r.seed;
  j["status"] = static_cast<int>(r.status);
  j["solved"] = r.solved;
  j["exact"] = r.exact;
  j["time"] = num(r.time);
  j["wall_time"] = num(r.wallTime);
  j["memory"] = num(r.memoryMb);
  j["length"] = num(r.length);
  j["smoothness"] = num(r.smoothness);
  j["metric_length"] = num(r.metricLength);
  j["interp_length"] = num(r.interpolatedLength);
  j["interp_smoothness"] = num(r.interpolatedSmoothness);
  j["interp_metric_length"] = num(r.interpolatedMetricLength);
  j["normalized_length"] = num(r.normalizedLength);
  j["goal_distance"] = num(r.goalDistance);
  j["first_solution"] = num(r.timeToFirstSolution);
  j["best_cost"] = num(r.bestCost);
  j["path_states"] = r.pathStates;
  j["interp_states"] = r.interpolatedStates;
  j["graph_states"] = r.graphStates;
  j["graph_motions"] = r.graphMotions;
  j["iterations"] = r.iterations;
  j["checks"] = r.collisionChecks;
  j["motions"] = r.motions;
  j["motion_checks"] = r.motionChecks;
  j["motion_seconds"] = num(r.motionSeconds);
  j["failure"] = r.failure;
  json prog = json::array();
  for (const auto& p : r.progress) prog.push_back(json::array({num(p.time), num(p.bestCost)}));
  j["progress"] = std::move(prog);
  json path = json::array();
  for (const auto& p : r.path) path.push_back(poseJson(p));
  j["path"] = std::move(path);
  json dense = json::array();
  for (const auto& p : r.interpolatedPath) dense.push_back(poseJson(p));
  j["interp_path"] = std::move(dense);
  return j.dump();
}

core::Result<RunRecord> runFromJson(std::string_view text) {
  try {
    const json j = json::parse(text);
    RunRecord r;
    r.planner = j.at("planner").get<std::string>();
    r.space = j.at("space").get<std::string>();
    r.problemIndex = j.at("problem").get<int>();
    r.runIndex = j.at("run").get<int>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.status = static_cast<RunStatus>(j.at("status").get<int>());
    r.solved = j.at("solved").get<bool>();
    r.exact = j.at("exact").get<bool>();
    r.time = getNum(j, "time");
    r.wallTime = getNum(j, "wall_time");
    r.memoryMb = getNum(j, "memory");
    r.length = getNum(j, "length");
    r.smoothness = getNum(j, "smoothness");
    r.metricLength = getNum(j, "metric_length");
    r.interpolatedLength = getNum(j, "interp_length");
    r.interpolatedSmoothness = getNum(j, "interp_smoothness");
    r.interpolatedMetricLength = getNum(j, "interp_metric_length");
    r.normalizedLength = getNum(j, "normalized_length");
    r.goalDistance = getNum(j, "goal_distance");
    r.timeToFirstSolution = getNum(j, "first_solution");
    r.bestCost = getNum(j, "best_cost");
    r.pathStates = j.at("path_states").get<long long>();
    r.interpolatedStates = j.at("interp_states").get<long long>();
    r.graphStates = j.at("graph_states").get<long long>();
    r.graphMotions = j.at("graph_motions").get<long long>();
    r.iterations = j.at("iterations").get<long long>();
    r.collisionChecks = j.at("checks").get<std::uint64_t>();
    r.motions = j.value("motions", -1LL);
    r.motionChecks = j.value("motion_checks", -1LL);
    r.motionSeconds = getNum(j, "motion_seconds");
    r.failure = j.at("failure").get<std::string>();
    for (const auto& p : j.at("progress")) {
      r.progress.push_back(
          {p.at(0).is_null() ? 0.0 : p.at(0).get<double>(),
           p.at(1).is_null() ? std::numeric_limits<double>::quiet_NaN() : p.at(1).get<double>()});
    }
    for (const auto& p : j.at("path")) r.path.push_back(poseFrom(p));
    if (j.contains("interp_path")) {
      for (const auto& p : j.at("interp_path")) r.interpolatedPath.push_back(poseFrom(p));
    }
    return r;
  } catch (const std::exception& e) {
    return core::Error{std::string("corrupt run record: ") + e.what()};
  }
}

}  // namespace voxbench::bench
