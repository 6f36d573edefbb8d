// voxbench::config's writer: toYaml(), the resolved configuration as YAML that parseConfig()
// reads back to the same settings.
#include <yaml-cpp/yaml.h>

#include <array>
#include <cassert>
#include <charconv>
#include <string>
#include <string_view>
#include <system_error>

#include "config_keys.hpp"
#include "voxbench/config/config.hpp"

namespace voxbench::config {
namespace {

using detail::kBoundKeys;

// Shortest text that parses back to exactly `v`, with a ".0" on whole numbers.
std::string formatDouble(double v) {
  std::array<char, 64> buf{};
  const auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  assert(ec == std::errc{});
  std::string s(buf.data(), ptr);
  if (s.find_first_of(".eEni") == std::string::npos) s += ".0";
  return s;
}

void emitNumber(YAML::Emitter& out, std::string_view key, double v) {
  out << YAML::Key << std::string(key) << YAML::Value << formatDouble(v);
}

// A `planner` ground truth is written as before methods existed (no method key), so that the
// resolved config, and with it a database's identity, stays as it was.
void emitPlannerTime(YAML::Emitter& out, std::string_view key, const PlannerTime& t,
                     const GroundTruth* gt = nullptr) {
  out << YAML::Key << std::string(key) << YAML::Value << YAML::BeginMap;
  const bool method = gt && gt->method != GroundTruthMethod::Planner;
  if (method) out << YAML::Key << "method" << YAML::Value << std::string(groundTruthMethodName(gt->method));
  out << YAML::Key << "planner" << YAML::Value << t.planner;
  emitNumber(out, "time", t.time);
  if (method) out << YAML::Key << "runs" << YAML::Value << gt->runs;
  // Written only when set, so that configs without it keep their resolved text (and identity).
  if (gt && !gt->checker.empty()) out << YAML::Key << "checker" << YAML::Value << gt->checker;
  out << YAML::Key << "params" << YAML::Value << YAML::BeginMap;
  for (const auto& p : t.params) out << YAML::Key << p.name << YAML::Value << p.value;
  out << YAML::EndMap;
  out << YAML::EndMap;
}

}  // namespace

std::string toYaml(const BenchmarkConfig& c) {
  YAML::Emitter out;
  out << YAML::Comment("voxbench resolved configuration" +
                       (c.sourceFile.empty() ? std::string() : " of " + c.sourceFile.string()));
  out << YAML::BeginMap;
  // the paper's keys
  emitNumber(out, "planner_timeout", c.plannerTimeout);
  out << YAML::Key << "interpolation_parameter" << YAML::Value << c.interpolationParameter;
  emitNumber(out, "octomap_voxel_size", c.octomapVoxelSize);
  out << YAML::Key << "state_spaces" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const SpaceType s : c.stateSpaces) out << std::string(spaceName(s));
  out << YAML::EndSeq;
  out << YAML::Key << "selected_planners" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& p : c.selectedPlanners) out << p;
  out << YAML::EndSeq;
  emitNumber(out, "min_turning_radius", c.minTurningRadius);
  out << YAML::Key << "state_space_bounds" << YAML::Value << YAML::BeginMap;
  for (const auto& k : kBoundKeys) emitNumber(out, k.name, c.bounds.*k.field);
  out << YAML::EndMap;
  out << YAML::Key << "robot_body_dimens" << YAML::Value << YAML::BeginMap;
  emitNumber(out, "x", c.robotBody.x);
  emitNumber(out, "y", c.robotBody.y);
  emitNumber(out, "z", c.robotBody.z);
  out << YAML::EndMap;
  emitNumber(out, "goal_tolerance", c.goalTolerance);
  emitNumber(out, "min_euclidean_dist_start_to_goal", c.minStartGoalDistance);
  out << YAML::Key << "epochs" << YAML::Value << c.epochs;
  out << YAML::Key << "batch_size" << YAML::Value << c.batchSize;
  emitNumber(out, "max_memory", c.maxMemoryMb);
  out << YAML::Key << "results_output_file" << YAML::Value << c.resultsOutputFile.string();
  // voxbench's keys
  out << YAML::Key << "octomap_file" << YAML::Value << c.octomapFile.string();
  out << YAML::Key << "seed" << YAML::Value << c.seed;
  emitNumber(out, "robot_z", c.robotZ);
  emitPlannerTime(out, "solvability_check", c.solvability);
  emitPlannerTime(out, "ground_truth", c.groundTruth, &c.groundTruth);
  emitNumber(out, "motion_check_resolution", c.motionCheckResolution);
  out << YAML::Key << "planner_params" << YAML::Value << YAML::BeginMap;
  for (const auto& [planner, params] : c.plannerParams) {
    out << YAML::Key << planner << YAML::Value << YAML::BeginMap;
    for (const auto& p : params) out << YAML::Key << p.name << YAML::Value << p.value;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "parallel_instances" << YAML::Value << c.parallelInstances;
  out << YAML::Key << "collision_checker" << YAML::Value << c.collisionChecker;
  out << YAML::Key << "isolation" << YAML::Value
      << std::string(c.isolation == Isolation::Process ? "process" : "none");
  emitNumber(out, "isolation_grace", c.killGrace);
  out << YAML::Key << "max_problem_attempts" << YAML::Value << c.maxProblemAttempts;
  out << YAML::Key << "max_sample_attempts" << YAML::Value << c.maxSampleAttempts;
  out << YAML::Key << "map_repair" << YAML::Value
      << std::string(c.repairInnerNodes ? "update_inner_occupancy" : "none");
  out << YAML::Key << "allow_outside_map" << YAML::Value << c.allowOutsideMap;
  out << YAML::Key << "ground_model" << YAML::Value
      << std::string(c.groundModel == GroundModel::Terrain ? "terrain" : "fixed_z");
  out << YAML::Key << "terrain" << YAML::Value << YAML::BeginMap;
  emitNumber(out, "clearance", c.terrain.clearance);
  emitNumber(out, "max_slope", c.terrain.maxSlope);
  emitNumber(out, "max_step", c.terrain.maxStep);
  emitNumber(out, "ground_band", c.terrain.groundBand);
  out << YAML::EndMap;
  out << YAML::EndMap;
  assert(out.good());
  return std::string(out.c_str()) + "\n";
}

}  // namespace voxbench::config
