#pragma once
// voxbench::config: the validated benchmark configuration.
//
// Index:
//   SpaceType, spaceName(), parseSpaceName() - the four state spaces.
//   Bounds, PlannerTime, ParamOverride        - parts of the config.
//   BenchmarkConfig                           - the whole validated aggregate.
//   loadConfig(), parseConfig()               - YAML -> BenchmarkConfig, every error at once.
//   toYaml()                                  - the resolved config, stored with the results.
//   sameSettings()                            - equality ignoring provenance (file, lines).
// Keys and their meaning are documented in the README ("Configuration reference").
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "voxbench/core/error.hpp"
#include "voxbench/core/geometry.hpp"

namespace voxbench::config {

enum class SpaceType { SE2, SE3, Dubins, Reeds };

/// "SE2", "SE3", "DUBINS", "REEDS".
[[nodiscard]] std::string_view spaceName(SpaceType s) noexcept;
/// Accepts the names above (case-insensitive); nullopt otherwise.
[[nodiscard]] std::optional<SpaceType> parseSpaceName(std::string_view name);
/// True for SE2, DUBINS and REEDS (planar spaces, box centre at robot_z).
[[nodiscard]] constexpr bool isPlanar(SpaceType s) noexcept {
  return s != SpaceType::SE3;
}

/// Sampling bounds (metres, radians). The paper's key is `state_space_boundries`.
struct Bounds {
  double minx = -10, maxx = 10, miny = -10, maxy = 10, minz = 0, maxz = 2;
  double minyaw = -3.14159265358979, maxyaw = 3.14159265358979;
  friend bool operator==(const Bounds&, const Bounds&) = default;
};

/// One `planner_params: {Planner: {name: value}}` entry, with where it came from.
struct ParamOverride {
  std::string name;
  std::string value;  // as written in YAML; OMPL's ParamSet parses it
  int line = 0;       // 1-based line in the config file
  friend bool operator==(const ParamOverride&, const ParamOverride&) = default;
};

/// A problem-making planner (solvability_check, ground_truth): canonical OMPL name, time budget
/// in seconds, and its own parameters (planner_params, which are for the benchmarked planners,
/// never reach it).
struct PlannerTime {
  std::string planner = "RRTstar";
  double time = 10.0;
  std::vector<ParamOverride> params{};
  friend bool operator==(const PlannerTime&, const PlannerTime&) = default;
};

/// How each problem's ground truth is found (`ground_truth.method`).
enum class GroundTruthMethod {
  Planner,   // `planner`: one run of `planner` for `time` (the paper's: RRT*, 500 s)
  Shortcut,  // `shortcut`: `runs` runs of `planner` sharing `time`, each path shortcut; the shortest
};

/// "planner", "shortcut".
[[nodiscard]] std::string_view groundTruthMethodName(GroundTruthMethod m) noexcept;

/// The ground-truth search (`ground_truth:`): a PlannerTime with its method. Without `method`, a
/// `ground_truth` that names a `planner` or `params` (configs from before methods) is `planner`.
struct GroundTruth : PlannerTime {
  GroundTruthMethod method = GroundTruthMethod::Shortcut;
  int runs = 1;  // shortcut: seeded runs of `planner`, each time / runs seconds
  /// The collision checker the search plans with ("fcl" or "voxel"); empty: `collision_checker`.
  /// Its path is accepted only if the config's own checker validates it too.
  std::string checker;
  friend bool operator==(const GroundTruth&, const GroundTruth&) = default;
};

/// The settings a method starts from when the config gives only some: `planner` is the paper's
/// RRT* for 500 s; `shortcut` is voxbench's default (see the README's configuration reference).
[[nodiscard]] GroundTruth defaultGroundTruth(GroundTruthMethod m);

/// Where a planar state's box stands: at robot_z (the paper's) or on the map's ground.
enum class GroundModel { FixedZ, Terrain };

/// The terrain ground model's limits (`terrain:` in YAML). Every value is positive.
struct TerrainSettings {
  double clearance = 0.1;   // m between the ground and the box's underside
  double maxSlope = 20.0;   // degrees: the steepest ground the box stands on (and SE3's tilt)
  double maxStep = 0.25;    // m: the highest step between neighbouring columns under the box
  double groundBand = 0.5;  // m: SE3 keeps the box's underside this close to the ground
  friend bool operator==(const TerrainSettings&, const TerrainSettings&) = default;
};

/// How each run is isolated from the benchmark process.
enum class Isolation { Process, None };

/// The complete, validated configuration of one benchmark. Plain data; copyable.
struct BenchmarkConfig {
  std::filesystem::path sourceFile;  // the YAML file it came from (empty if from text)

  // --- the paper's keys ---
  double plannerTimeout = 1.0;                            // planner_timeout, s
  int interpolationParameter = 120;                       // interpolation_parameter, states
  double octomapVoxelSize = 0.0;                          // octomap_voxel_size, m; 0 = take the map's
  std::vector<SpaceType> stateSpaces{SpaceType::SE2};     // selected_state_space / state_spaces
  std::vector<std::string> selectedPlanners;              // canonical OMPL names, config order
  double minTurningRadius = 1.5;                          // min_turning_radius, m (DUBINS, REEDS)
  Bounds bounds{};                                        // state_space_boundries / state_space_bounds
  core::BoxSize robotBody{};                              // robot_body_dimens {x,y,z}, m
  double goalTolerance = 0.2;                             // goal_tolerance, m
  double minStartGoalDistance = 10.0;                     // min_euclidean_dist_start_to_goal, m
  int epochs = 5;                                         // epochs: problems per state space
  int batchSize = 2;                                      // batch_size: runs per planner per problem
  double maxMemoryMb = 4096.0;                            // max_memory, MB
  std::filesystem::path resultsOutputFile{"results.db"};  // results_output_file (resolved)

  // --- voxbench's keys ---
  std::filesystem::path octomapFile;         // octomap_file (resolved against the config's folder)
  std::uint64_t seed = 1;                    // seed
  double robotZ = 0.5;                       // robot_z, m: box-centre height in planar spaces
  PlannerTime solvability{"RRTstar", 10.0};  // solvability_check {planner, time, params}
  GroundTruth groundTruth = defaultGroundTruth(GroundTruthMethod::Shortcut);  // ground_truth
  double motionCheckResolution = 0.0;  // motion_check_resolution, m; 0 = map resolution
  std::map<std::string, std::vector<ParamOverride>> plannerParams;  // planner_params
  int parallelInstances = 8;                                        // parallel_instances (CForest, APS)
  std::string collisionChecker = "voxel";    // collision_checker: voxel (default, exact) | fcl (reference)
  Isolation isolation = Isolation::Process;  // isolation: process | none
  double killGrace = 5.0;                    // isolation_grace, s beyond the time budget
  int maxProblemAttempts = 200;              // max_problem_attempts: candidate pairs per problem
  int maxSampleAttempts = 10000;             // max_sample_attempts: samples per valid pose
  bool repairInnerNodes = false;             // map_repair: none | update_inner_occupancy
  bool allowOutsideMap = false;              // allow_outside_map: bounds or robot_z beyond the map's extent
  GroundModel groundModel = GroundModel::FixedZ;  // ground_model: fixed_z | terrain
  TerrainSettings terrain{};                      // terrain: {clearance, max_slope, max_step, ground_band}

  /// Every field, provenance included; see sameSettings() for the comparison without it.
  friend bool operator==(const BenchmarkConfig&, const BenchmarkConfig&) = default;
};

/// Reads and validates `path`. Relative paths inside resolve against the file's folder.
/// On failure the Error lists every problem found, each naming file, line and key.
[[nodiscard]] core::Result<BenchmarkConfig> loadConfig(const std::filesystem::path& path);

/// How parseConfig() treats files the config names.
struct ParseOptions {
  /// Check that octomap_file exists. Off for a configuration read back from a results
  /// database, which may have been moved to another machine since.
  bool requireFiles = true;
};

/// Parses YAML text. `sourceName` is used in messages; `baseDir` resolves relative paths.
[[nodiscard]] core::Result<BenchmarkConfig> parseConfig(std::string_view yamlText,
                                                        const std::string& sourceName,
                                                        const std::filesystem::path& baseDir,
                                                        ParseOptions options = {});

/// The resolved config as YAML (every key, defaults filled in, paths absolute, canonical
/// planner names, `state_spaces:` list form). parseConfig() of it gives back the same settings.
[[nodiscard]] std::string toYaml(const BenchmarkConfig& config);

/// True when `a` and `b` configure the same benchmark: every field equal except the provenance
/// (`sourceFile` and each ParamOverride's `line`). This is what a toYaml() round trip keeps.
[[nodiscard]] bool sameSettings(const BenchmarkConfig& a, const BenchmarkConfig& b);

}  // namespace voxbench::config
