#include "voxbench/bench/records.hpp"

#include <cmath>
#include <limits>
#include <optional>

#include <nlohmann/json.hpp>

#include "voxbench/bench/run_columns.hpp"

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
json poseJson(const core::Pose& p) {
  return json::array({p.x, p.y, p.z, p.roll, p.pitch, p.yaw});
}
json posesJson(const std::vector<core::Pose>& poses) {
  json a = json::array();
  for (const auto& p : poses) a.push_back(poseJson(p));
  return a;
}
core::Pose poseFrom(const json& a) {
  return {a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>(),
          a.at(3).get<double>(), a.at(4).get<double>(), a.at(5).get<double>()};
}
}  // namespace

std::string posesToJson(const std::vector<core::Pose>& poses) {
  return posesJson(poses).dump();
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

// The wire format between a run's child process and the parent: the stored columns
// (runColumns(), by their SQL names) plus the fields that live beside them in the database.
std::string toJson(const RunRecord& r) {
  json j;
  j["planner"] = r.planner;
  j["space"] = r.space;
  j["seed"] = r.seed;
  j["failure"] = r.failure;
  for (const RunColumn& c : runColumns()) {
    const std::optional<double> v = c.value(r);
    j[c.column()] = v ? json(*v) : json(nullptr);
  }
  json prog = json::array();
  for (const auto& p : r.progress) prog.push_back(json::array({num(p.time), num(p.bestCost)}));
  j["progress"] = std::move(prog);
  j["path"] = posesJson(r.path);
  j["interp_path"] = posesJson(r.interpolatedPath);
  return j.dump();
}

core::Result<RunRecord> runFromJson(std::string_view text) {
  try {
    const json j = json::parse(text);
    RunRecord r;
    r.planner = j.at("planner").get<std::string>();
    r.space = j.at("space").get<std::string>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.failure = j.at("failure").get<std::string>();
    for (const RunColumn& c : runColumns()) {
      const json& v = j.at(c.column());
      c.set(r, v.is_null() ? std::nullopt : std::optional<double>(v.get<double>()));
    }
    for (const auto& p : j.at("progress")) {
      r.progress.push_back(
          {p.at(0).is_null() ? 0.0 : p.at(0).get<double>(),
           p.at(1).is_null() ? std::numeric_limits<double>::quiet_NaN() : p.at(1).get<double>()});
    }
    for (const auto& p : j.at("path")) r.path.push_back(poseFrom(p));
    for (const auto& p : j.at("interp_path")) r.interpolatedPath.push_back(poseFrom(p));
    return r;
  } catch (const std::exception& e) {
    return core::Error{std::string("corrupt run record: ") + e.what()};
  }
}

}  // namespace voxbench::bench
