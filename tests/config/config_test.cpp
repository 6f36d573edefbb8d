// Tests of the config module: the YAML loader, its error reports and toYaml().
#include <gtest/gtest.h>

#include <unistd.h>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "voxbench/config/config.hpp"
#include "voxbench/config/planner_names.hpp"

namespace voxbench::config {
namespace {

namespace fs = std::filesystem;

const std::string kMap = VOXBENCH_ASSETS_DIR "/maps/forest_gen_forest0.bt";
const std::string kSource = "configs/x.yaml";

// The paper's listing (with its full planner list), plus the one key voxbench requires.
std::string paperConfig() {
  return R"(planner_timeout: 1.0 # amount of time allowed for planner to get a solution
interpolation_parameter: 120 # uniformly interpolate the final path
octomap_topic: "octomap" #  ROS topic to subscribe for an OctoMap
octomap_voxel_size: 0.2 # cell size for subscribed OctoMap
selected_state_space: "SE2" # other options are; "DUBINS","REEDS","SE3"
selected_planners: ["RRT*", "PRMstar", "LazyPRMstar", "RRTsharp", "RRTXstatic",
                    "InformedRRTstar", "BITstar", "ABITstar", "AITstar", "LBTRRT", "SST",
                    "SPARS", "SPARStwo", "FMT", "CForest", "AnytimePathShortening"]
min_turning_radius: 1.5 #For DUBINS AND REEDS
state_space_boundries: # sampling is always within these boundaries
  minx: -100.0
  maxx: 100.0
  miny: -50.0
  maxy: 50.0
  minz: 0.0
  maxz: 2.0
  minyaw: -3.14
  maxyaw: 3.14
robot_body_dimens: #3D box surrounding robot
  x: 1.5
  y: 1.5
  z: 0.5
goal_tolerance: 0.2  # in meters
min_euclidean_dist_start_to_goal: 65.0 # in meters
epochs: 20 # desired number of valid pairs of start/goal poses
batch_size: 5 # run each planner this times for a valid pair start/goal pose
max_memory: 4096 # MB
results_output_file: "/path_to/result.log"
visualize_a_sample_benchmark: true
sample_benchmark_plans_topic: "benchmark_plan"
octomap_file: ")" +
         kMap + "\"\n";
}

// A valid minimal config; `extra` lines are appended (starting at line 3).
std::string minimal(const std::string& extra = "") {
  return "octomap_file: \"" + kMap + "\"\nselected_planners: [RRTstar]\n" + extra;
}

core::Result<BenchmarkConfig> parse(const std::string& yaml) {
  return parseConfig(yaml, kSource, "/tmp/voxbench-configs");
}

// Every error line of a failed parse, or a failure when the parse succeeded.
std::vector<std::string> errorsOf(const core::Result<BenchmarkConfig>& r) {
  if (r.ok()) {
    ADD_FAILURE() << "expected the config to be rejected";
    return {};
  }
  return r.error().details;
}

// True when some error line starts with "configs/x.yaml:<line>: <path>: " and contains `text`.
::testing::AssertionResult hasError(const core::Result<BenchmarkConfig>& r, int line, const std::string& path,
                                    const std::string& text) {
  if (r.ok()) return ::testing::AssertionFailure() << "the config was accepted";
  const std::string prefix = kSource + ":" + std::to_string(line) + ": " + path + ": ";
  for (const auto& e : r.error().details) {
    if (e.rfind(prefix, 0) == 0 && e.find(text) != std::string::npos) {
      return ::testing::AssertionSuccess();
    }
  }
  return ::testing::AssertionFailure() << "no error \"" << prefix << "..." << text << "\" in\n"
                                       << r.error().describe();
}

// A fresh folder under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = fs::temp_directory_path() /
            ("voxbench_config_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  [[nodiscard]] const fs::path& path() const { return path_; }
  fs::path write(const fs::path& relative, const std::string& text) const {
    const fs::path p = path_ / relative;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }

 private:
  fs::path path_;
};

// ---- valid configs ----

TEST(ParseConfig, ThePaperListingParsesWithItsValues) {
  const auto r = parse(paperConfig());
  ASSERT_TRUE(r.ok()) << r.error().describe();
  const BenchmarkConfig& c = *r;
  EXPECT_DOUBLE_EQ(c.plannerTimeout, 1.0);
  EXPECT_EQ(c.interpolationParameter, 120);
  EXPECT_DOUBLE_EQ(c.octomapVoxelSize, 0.2);
  EXPECT_EQ(c.stateSpaces, std::vector<SpaceType>{SpaceType::SE2});
  ASSERT_EQ(c.selectedPlanners.size(), 16u);
  EXPECT_EQ(c.selectedPlanners.front(), "RRTstar");
  EXPECT_EQ(c.selectedPlanners[1], "PRMstar");
  EXPECT_DOUBLE_EQ(c.minTurningRadius, 1.5);
  EXPECT_EQ(c.bounds, (Bounds{-100, 100, -50, 50, 0, 2, -3.14, 3.14}));
  EXPECT_EQ(c.robotBody, (core::BoxSize{1.5, 1.5, 0.5}));
  EXPECT_DOUBLE_EQ(c.goalTolerance, 0.2);
  EXPECT_DOUBLE_EQ(c.minStartGoalDistance, 65.0);
  EXPECT_EQ(c.epochs, 20);
  EXPECT_EQ(c.batchSize, 5);
  EXPECT_DOUBLE_EQ(c.maxMemoryMb, 4096.0);
  EXPECT_EQ(c.resultsOutputFile, fs::path("/path_to/result.log"));
  EXPECT_EQ(c.octomapFile, fs::path(kMap).lexically_normal());
  EXPECT_TRUE(c.sourceFile.empty());
}

TEST(ParseConfig, ThePapersRosOnlyKeysAreAcceptedAndIgnored) {
  const auto r =
      parse(minimal("octomap_topic: octomap\nvisualize_a_sample_benchmark: true\n"
                    "sample_benchmark_plans_topic: {any: [thing]}\n"));
  ASSERT_TRUE(r.ok()) << r.error().describe();
  EXPECT_TRUE(sameSettings(*r, *parse(minimal())));
}

TEST(ParseConfig, AbsentKeysTakeTheHeaderDefaults) {
  const auto r = parse(minimal());
  ASSERT_TRUE(r.ok()) << r.error().describe();
  BenchmarkConfig expected;
  expected.selectedPlanners = {"RRTstar"};
  expected.octomapFile = fs::path(kMap).lexically_normal();
  expected.resultsOutputFile = "/tmp/voxbench-configs/results.db";
  EXPECT_EQ(*r, expected);
}

TEST(ParseConfig, PlannerAliasesMapToCanonicalNames) {
  const auto r = parse("octomap_file: \"" + kMap +
                       "\"\nselected_planners: [\"RRT*\", \"PRM*\", APS, \"FMT*\", \"RRT#\", "
                       "\"Informed RRT*\", cforest]\n");
  ASSERT_TRUE(r.ok()) << r.error().describe();
  EXPECT_EQ(r->selectedPlanners, (std::vector<std::string>{"RRTstar", "PRMstar", "AnytimePathShortening",
                                                           "FMT", "RRTsharp", "InformedRRTstar", "CForest"}));
}

TEST(ParseConfig, AStateSpacesListIsReadInOrder) {
  const auto r = parse(minimal("state_spaces: [se3, DUBINS, Reeds, SE2]\n"));
  ASSERT_TRUE(r.ok()) << r.error().describe();
  EXPECT_EQ(r->stateSpaces,
            (std::vector<SpaceType>{SpaceType::SE3, SpaceType::Dubins, SpaceType::Reeds, SpaceType::SE2}));
}

TEST(ParseConfig, EqualMinzAndMaxzAreAllowed) {
  const auto r =
      parse(minimal("state_space_bounds: {minx: -1, maxx: 1, miny: -2, maxy: 2, "
                    "minz: 0.5, maxz: 0.5, minyaw: -3, maxyaw: 3}\n"));
  ASSERT_TRUE(r.ok()) << r.error().describe();
  EXPECT_DOUBLE_EQ(r->bounds.minz, 0.5);
  EXPECT_DOUBLE_EQ(r->bounds.maxz, 0.5);
  EXPECT_DOUBLE_EQ(r->bounds.maxy, 2.0);
}

TEST(ParseConfig, VoxbenchKeysAreRead) {
  const auto r = parse(minimal(R"(seed: 18446744073709551615
robot_z: 0.25
solvability_check: {planner: "RRT*", time: 5}
ground_truth: {planner: "BIT*", time: 600}
motion_check_resolution: 0.05
parallel_instances: 4
collision_checker: Voxel
isolation: none
isolation_grace: 0
max_problem_attempts: 7
max_sample_attempts: 99
)"));
  ASSERT_TRUE(r.ok()) << r.error().describe();
  EXPECT_EQ(r->seed, 18446744073709551615ull);
  EXPECT_DOUBLE_EQ(r->robotZ, 0.25);
  EXPECT_EQ(r->solvability, (PlannerTime{"RRTstar", 5.0}));
  EXPECT_EQ(r->groundTruth, (PlannerTime{"BITstar", 600.0}));
  EXPECT_DOUBLE_EQ(r->motionCheckResolution, 0.05);
  EXPECT_EQ(r->parallelInstances, 4);
  EXPECT_EQ(r->collisionChecker, "voxel");
  EXPECT_EQ(r->isolation, Isolation::None);
  EXPECT_DOUBLE_EQ(r->killGrace, 0.0);
  EXPECT_EQ(r->maxProblemAttempts, 7);
  EXPECT_EQ(r->maxSampleAttempts, 99);
}

TEST(ParseConfig, GroundTruthMethodsAndTheirDefaults) {
  // No ground_truth, or one without planner and params: the default shortcut method.
  const auto none = parse(minimal());
  ASSERT_TRUE(none.ok()) << none.error().describe();
  EXPECT_EQ(none->groundTruth, defaultGroundTruth(GroundTruthMethod::Shortcut));
  const auto timeOnly = parse(minimal("ground_truth: {time: 12}\n"));
  ASSERT_TRUE(timeOnly.ok());
  EXPECT_EQ(timeOnly->groundTruth.method, GroundTruthMethod::Shortcut);
  EXPECT_EQ(timeOnly->groundTruth.runs, defaultGroundTruth(GroundTruthMethod::Shortcut).runs);
  // A map that names a planner or params, as every config before methods did, is `planner`,
  // starting from the paper's RRT* for 500 s.
  const auto legacy = parse(minimal("ground_truth: {planner: \"BIT*\"}\n"));
  ASSERT_TRUE(legacy.ok());
  EXPECT_EQ(legacy->groundTruth.method, GroundTruthMethod::Planner);
  EXPECT_EQ(legacy->groundTruth, (PlannerTime{"BITstar", 500.0}));
  const auto params = parse(minimal("ground_truth: {params: {range: 2}}\n"));
  ASSERT_TRUE(params.ok());
  EXPECT_EQ(params->groundTruth.method, GroundTruthMethod::Planner);
  EXPECT_EQ(params->groundTruth.planner, "RRTstar");
  const auto shortcut =
      parse(minimal("ground_truth: {method: Shortcut, planner: RRTstar, time: 20, runs: 4}\n"));
  ASSERT_TRUE(shortcut.ok()) << shortcut.error().describe();
  EXPECT_EQ(shortcut->groundTruth.method, GroundTruthMethod::Shortcut);
  EXPECT_EQ(shortcut->groundTruth, (PlannerTime{"RRTstar", 20.0}));
  EXPECT_EQ(shortcut->groundTruth.runs, 4);
  const auto planner = parse(minimal("ground_truth: {method: planner}\n"));
  ASSERT_TRUE(planner.ok());
  EXPECT_EQ(planner->groundTruth, defaultGroundTruth(GroundTruthMethod::Planner));
}

TEST(ConfigErrors, AnUnknownGroundTruthMethodOrRunsOfThePlannerMethodAreRefused) {
  const auto r = parse(minimal("ground_truth:\n  method: lattice\n  time: 5\n"));
  EXPECT_TRUE(hasError(r, 4, "ground_truth.method", "expected one of planner, shortcut, got \"lattice\""));
  const auto runs = parse(minimal("ground_truth: {method: planner, runs: 3}\n"));
  EXPECT_TRUE(hasError(runs, 3, "ground_truth.runs", "runs applies only to method: shortcut"));
  const auto zero = parse(minimal("ground_truth: {method: shortcut, runs: 0}\n"));
  EXPECT_TRUE(hasError(zero, 3, "ground_truth.runs", "expected an integer from 1 to 1000"));
  const auto typo = parse(minimal("ground_truth: {methd: shortcut}\n"));
  EXPECT_TRUE(hasError(typo, 3, "ground_truth.methd", "unknown key; did you mean method?"));
}

TEST(ConfigErrors, AGroundTruthCheckerMustBeFclOrVoxel) {
  const auto r = parse(minimal("ground_truth:\n  method: shortcut\n  checker: gpu\n"));
  EXPECT_TRUE(hasError(r, 5, "ground_truth.checker", "expected one of fcl, voxel, got \"gpu\""));
}

TEST(ToYaml, AGroundTruthCheckerRoundTripsAndIsWrittenOnlyWhenGiven) {
  const auto s = parse(minimal("collision_checker: fcl\nground_truth: {method: shortcut, checker: voxel}\n"));
  ASSERT_TRUE(s.ok()) << s.error().describe();
  EXPECT_EQ(s->groundTruth.checker, "voxel");
  EXPECT_EQ(s->collisionChecker, "fcl");
  const std::string yaml = toYaml(*s);
  EXPECT_NE(yaml.find("  checker: voxel\n"), std::string::npos) << yaml;
  const auto back = parse(yaml);
  ASSERT_TRUE(back.ok()) << back.error().describe();
  EXPECT_TRUE(sameSettings(*s, *back));
  const auto plain = parse(minimal("collision_checker: fcl\nground_truth: {method: shortcut}\n"));
  ASSERT_TRUE(plain.ok());
  EXPECT_TRUE(plain->groundTruth.checker.empty());
  EXPECT_EQ(toYaml(*plain).find("  checker:"), std::string::npos);
  EXPECT_FALSE(sameSettings(*s, *plain))
      << "a database made with one ground-truth checker is not the other's";
}

TEST(ToYaml, AShortcutGroundTruthRoundTripsAndAPlannerOneIsWrittenAsBeforeMethods) {
  const auto s = parse(minimal("ground_truth: {method: shortcut, planner: BITstar, time: 9, runs: 2}\n"));
  ASSERT_TRUE(s.ok());
  const std::string yaml = toYaml(*s);
  EXPECT_NE(yaml.find("method: shortcut"), std::string::npos) << yaml;
  const auto back = parse(yaml);
  ASSERT_TRUE(back.ok()) << back.error().describe();
  EXPECT_TRUE(sameSettings(*s, *back));
  EXPECT_EQ(back->groundTruth.runs, 2);
  const auto p = parse(minimal("ground_truth: {method: planner, planner: RRTstar, time: 30}\n"));
  ASSERT_TRUE(p.ok());
  const std::string py = toYaml(*p);
  EXPECT_EQ(py.find("method"), std::string::npos) << py;
  EXPECT_NE(py.find("ground_truth:\n  planner: RRTstar\n  time: 30.0\n  params:"), std::string::npos) << py;
  const auto pback = parse(py);
  ASSERT_TRUE(pback.ok());
  EXPECT_TRUE(sameSettings(*p, *pback));
}

TEST(ParseConfig, PlannerParamsKeepTheirYamlTextAndLineUnderTheCanonicalName) {
  const auto r =
      parse(minimal("planner_params:\n"         // line 3
                    "  \"RRT*\":\n"             // line 4
                    "    range: 2.50\n"         // line 5
                    "    goal_bias: \"0.1\"\n"  // line 6
                    "  BITstar: {samples_per_batch: 100}\n"));
  ASSERT_TRUE(r.ok()) << r.error().describe();
  ASSERT_EQ(r->plannerParams.count("RRTstar"), 1u);
  const auto& rrt = r->plannerParams.at("RRTstar");
  ASSERT_EQ(rrt.size(), 2u);
  EXPECT_EQ(rrt[0], (ParamOverride{"range", "2.50", 5}));
  EXPECT_EQ(rrt[1], (ParamOverride{"goal_bias", "0.1", 6}));
  EXPECT_EQ(r->plannerParams.at("BITstar"), (std::vector<ParamOverride>{{"samples_per_batch", "100", 7}}));
}

TEST(SpaceNames, RoundTripAndParseCaseInsensitively) {
  for (const SpaceType s : {SpaceType::SE2, SpaceType::SE3, SpaceType::Dubins, SpaceType::Reeds}) {
    EXPECT_EQ(parseSpaceName(spaceName(s)), s);
  }
  EXPECT_EQ(parseSpaceName("dubins"), SpaceType::Dubins);
  EXPECT_EQ(parseSpaceName("SE4"), std::nullopt);
}

// ---- errors ----

// Values that parse but make no sense get a bound each, named in the message.
TEST(ConfigErrors, ValuesBeyondTheirSaneBoundsAreRefused) {
  for (const auto& [text, expected] : std::vector<std::pair<std::string, std::string>>{
           {"planner_timeout: 1e12\n",
            "planner_timeout: expected a positive number of seconds, at most 86400"},
           {"interpolation_parameter: 2000000000\n",
            "interpolation_parameter: expected an integer from 2 to 100000"},
           {"epochs: 1000000000\n", "epochs: expected an integer from 1 to 100000"},
           {"max_memory: 1\n", "max_memory: expected a number of megabytes from 64 to 1048576"},
           {"max_memory: 1e300\n", "max_memory: expected a number of megabytes from 64 to 1048576"},
           {"robot_body_dimens: {x: 1000, y: 1, z: 1}\n",
            "robot_body_dimens.x: expected a positive number of metres, at most 100"},
           {"octomap_voxel_size: 1e30\n", "octomap_voxel_size: expected a number of metres from 0"}}) {
    const auto r = parse(minimal(text));
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_NE(r.error().describe().find(expected), std::string::npos) << r.error().describe();
  }
}

// Found by tests/fuzz (fuzz_config): yaml-cpp 0.7 skips a NUL and loops on what follows; YAML
// allows no control character but tab and line ends, so the reader refuses them, naming the line.
TEST(ConfigErrors, AControlCharacterIsMalformedYamlNamingItsLine) {
  for (const std::string& text :
       {std::string("\0,\x02\0009#P:\0 ", 10), std::string("seed: 3\n\x01"), std::string("seed: 3\x7f\n")}) {
    const auto r = parse(text);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().describe().find("control character"), std::string::npos) << r.error().describe();
  }
  const auto r = parse(std::string("seed: 3\n\x01"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().describe().find(":2:"), std::string::npos) << r.error().describe();
}

// Found by tests/fuzz (fuzz_config): yaml-cpp 0.7 loops allocating memory on a ',' that starts a
// token outside a flow collection; the event budget stops it and the reader refuses the text.
TEST(ConfigErrors, AStrayCommaIsMalformedYamlNotAnEndlessLoop) {
  for (const std::string text :
       {",# smal#l.", ",",     " ,",   "#c\n,",    "- a\n,",  "? ,",      "- ,",
        "!,",         "! ,",   "&a ,", "--- !,",   "!!str ,", "!<a> ,",   "&a !b ,",
        "- a\n!,",    "\"\",", "'' ,", "\"\"&a ,", "[a],",    "{a: 1} ,", "a: [1],"}) {
    const auto r = parse(text);
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_NE(r.error().describe().find("malformed YAML"), std::string::npos) << r.error().describe();
  }
  EXPECT_TRUE(parse(minimal("state_spaces: [SE2, SE3]\nseed: 3 # a, b\n")).ok());
  EXPECT_TRUE(parse(minimal("results_output_file: \"a,b.db\"\n")).ok());
  EXPECT_TRUE(parse(minimal("seed: !!int 3\nresults_output_file: &f wow!,a&b.db\n")).ok());
}

// Found by tests/fuzz (fuzz_config): yaml-cpp 0.7 never returns on this text, which no character
// pre-check recognises: it produces values without reading further. The reader counts the parser's
// events and stops it, naming the line where it loops.
TEST(ConfigErrors, TextOnWhichTheYamlParserNeverReturnsIsRefusedNamingTheLine) {
  std::ifstream in(std::string(VOXBENCH_TEST_DATA_DIR) + "/yaml_cpp_loops.yaml", std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(text.size(), 1000u);
  const auto r = parse(text);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(
      r.error().describe().find("configs/x.yaml:17: malformed YAML: the YAML reader (yaml-cpp 0.7) loops "
                                "here without reading further"),
      std::string::npos)
      << r.error().describe();
}

// Commas inside plain scalars are ordinary text: yaml-cpp reads them, so the reader must too
// (a character pre-check once refused these as "a ',' outside a [list] or {map}").
TEST(ConfigErrors, CommasInsidePlainScalarsAreText) {
  for (const std::string value :
       {"say \"hi\", bob.db", "see [1], page 2.db", "sets {a}, b.db", "a:,b.db", "a -,b.db", "a [b], c.db"}) {
    const auto r = parse(minimal("results_output_file: " + value + "\n"));
    ASSERT_TRUE(r.ok()) << value << "\n" << r.error().describe();
    EXPECT_EQ(r.value().resultsOutputFile.filename().string(), value.substr(value.rfind('/') + 1)) << value;
  }
}

// The densest valid YAML stays far under the event budget (4 events a byte): it reaches the
// config reader, which reports what it is, never "loops".
TEST(ConfigErrors, DenseValidYamlIsReadNotTakenForALoop) {
  std::string flow = "extra: [", many = "extra:\n";
  for (int i = 0; i < 2000; ++i) flow += "[:],{},";
  for (int i = 0; i < 2000; ++i) many += "  - ~\n  - *a\n  - &a []\n";
  for (const std::string& text : {minimal(flow + "]\n"), minimal(many), minimal(std::string(3000, '\n'))}) {
    const auto r = parse(text);
    const std::string said = r.ok() ? "" : r.error().describe();
    EXPECT_EQ(said.find("loops"), std::string::npos) << said.substr(0, 400);
  }
}

TEST(ConfigErrors, ANegativeTimeoutNamesFileLineKeyAndExpectation) {
  const auto r = parse(minimal("planner_timeout: -1\n"));
  const auto errors = errorsOf(r);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(
      errors[0],
      "configs/x.yaml:3: planner_timeout: expected a positive number of seconds, at most 86400 (one day), "
      "got \"-1\"");
  EXPECT_EQ(r.error().message, "configs/x.yaml: 1 error in the configuration");
}

TEST(ConfigErrors, ZeroTimeoutsAreRejected) {
  const auto r = parse(minimal("planner_timeout: 0\nground_truth: {time: 0}\n"));
  EXPECT_TRUE(hasError(r, 3, "planner_timeout",
                       "expected a positive number of seconds, at most 86400 (one day), got \"0\""));
  EXPECT_TRUE(hasError(r, 4, "ground_truth.time", "expected a positive number of seconds"));
}

TEST(ConfigErrors, AStringWhereANumberIsExpectedIsAWrongType) {
  const auto r = parse(minimal("goal_tolerance: small\nmax_memory: \"4096\"\nrobot_z: [1]\n"));
  EXPECT_TRUE(hasError(r, 3, "goal_tolerance", "expected a non-negative number of metres, got \"small\""));
  EXPECT_TRUE(hasError(r, 4, "max_memory",
                       "expected a number of megabytes from 64 to 1048576 (1 TiB): the memory each run may "
                       "add, got the string \"4096\""));
  EXPECT_TRUE(hasError(r, 5, "robot_z", "expected a number of metres, got a list"));
}

TEST(ConfigErrors, AMapWhereAListIsExpectedIsAWrongType) {
  const auto r = parse("octomap_file: \"" + kMap + "\"\nselected_planners: {RRTstar: 1}\n");
  EXPECT_TRUE(hasError(r, 2, "selected_planners", "expected a non-empty list of planners"));
  EXPECT_TRUE(hasError(r, 2, "selected_planners", "got a map"));
}

TEST(ConfigErrors, IntegerKeysRejectFractionsAndTooSmallValues) {
  const auto r =
      parse(minimal("interpolation_parameter: 1\nepochs: 2.5\nbatch_size: 0\n"
                    "parallel_instances: -2\nmax_problem_attempts: 0\n"
                    "max_sample_attempts: many\n"));
  EXPECT_TRUE(hasError(r, 3, "interpolation_parameter", "expected an integer from 2 to 100000, got \"1\""));
  EXPECT_TRUE(hasError(r, 4, "epochs", "expected an integer from 1 to 100000, got \"2.5\""));
  EXPECT_TRUE(hasError(r, 5, "batch_size", "expected an integer from 1 to 100000, got \"0\""));
  EXPECT_TRUE(hasError(r, 6, "parallel_instances", "expected an integer >= 1"));
  EXPECT_TRUE(hasError(r, 7, "max_problem_attempts", "expected an integer >= 1"));
  EXPECT_TRUE(hasError(r, 8, "max_sample_attempts", "expected an integer >= 1, got \"many\""));
}

TEST(ConfigErrors, NegativeDistancesAndSizesAreRejected) {
  const auto r =
      parse(minimal("goal_tolerance: -0.1\nmin_euclidean_dist_start_to_goal: -5\n"
                    "min_turning_radius: 0\noctomap_voxel_size: -0.2\n"
                    "motion_check_resolution: -0.01\nisolation_grace: -1\n"
                    "seed: -3\n"));
  EXPECT_TRUE(hasError(r, 3, "goal_tolerance", "expected a non-negative number of metres"));
  EXPECT_TRUE(hasError(r, 4, "min_euclidean_dist_start_to_goal", "expected a non-negative number of metres"));
  EXPECT_TRUE(hasError(r, 5, "min_turning_radius", "expected a positive number of metres, got \"0\""));
  EXPECT_TRUE(hasError(r, 6, "octomap_voxel_size",
                       "expected a number of metres from 0 (the map's resolution) to 100"));
  EXPECT_TRUE(hasError(r, 7, "motion_check_resolution", "expected a positive number of metres"));
  EXPECT_TRUE(hasError(r, 8, "isolation_grace", "expected a non-negative number of seconds"));
  EXPECT_TRUE(hasError(r, 9, "seed", "expected a non-negative integer"));
}

TEST(ConfigErrors, MinGreaterThanMaxNamesBothKeys) {
  const auto r = parse(minimal(R"(state_space_boundries:
  minx: 5
  maxx: -5
  miny: 0
  maxy: 1
  minz: 3
  maxz: 2
  minyaw: -3.14
  maxyaw: 3.14
)"));
  EXPECT_TRUE(hasError(r, 4, "state_space_boundries.minx", "expected minx < maxx, got minx 5 > maxx -5"));
  EXPECT_TRUE(hasError(r, 8, "state_space_boundries.minz", "expected minz <= maxz, got minz 3 > maxz 2"));
  EXPECT_EQ(errorsOf(r).size(), 2u);
}

TEST(ConfigErrors, AMissingBoundsSubkeyIsReportedWithItsPath) {
  const auto r =
      parse(minimal("state_space_bounds:\n  minx: 0\n  maxx: 1\n  miny: 0\n  maxy: 1\n"
                    "  minz: 0\n  maxz: 1\n  minyaw: x\n"));
  EXPECT_TRUE(
      hasError(r, 3, "state_space_bounds.maxyaw", "missing required key; expected a number of radians"));
  EXPECT_TRUE(hasError(r, 10, "state_space_bounds.minyaw", "expected a number of radians, got \"x\""));
}

TEST(ConfigErrors, BothBoundsSpellingsTogetherAreRejected) {
  const auto r = parse(minimal("state_space_boundries: {}\nstate_space_bounds: {}\n"));
  EXPECT_TRUE(hasError(r, 4, "state_space_bounds", "cannot be combined with state_space_boundries (line 3)"));
}

TEST(ConfigErrors, RobotBodyDimensionsMustBePositiveAndComplete) {
  const auto r = parse(minimal("robot_body_dimens:\n  x: 0\n  y: -1\n"));
  EXPECT_TRUE(
      hasError(r, 4, "robot_body_dimens.x",
               "expected a positive number of metres, at most 100 (a ground robot's box), got \"0\""));
  EXPECT_TRUE(hasError(r, 5, "robot_body_dimens.y", "expected a positive number of metres"));
  EXPECT_TRUE(hasError(r, 3, "robot_body_dimens.z", "missing required key"));
}

TEST(ConfigErrors, AnUnknownPlannerListsEveryValidName) {
  const auto r = parse("octomap_file: \"" + kMap + "\"\nselected_planners:\n  - RRTstar\n  - RRTfast\n");
  ASSERT_TRUE(hasError(r, 4, "selected_planners[1]", "unknown planner \"RRTfast\"; expected one of"));
  for (const auto& name : plannerNames()) {
    EXPECT_TRUE(hasError(r, 4, "selected_planners[1]", name)) << name;
  }
}

TEST(ConfigErrors, UnknownPlannersInSolvabilityGroundTruthAndParamsAreReported) {
  const auto r =
      parse(minimal("solvability_check: {planner: Dijkstra}\n"
                    "ground_truth:\n  planner: [RRTstar]\n"
                    "planner_params:\n  Foo: {range: 1}\n"));
  EXPECT_TRUE(
      hasError(r, 3, "solvability_check.planner", "unknown planner \"Dijkstra\"; expected one of PRMstar"));
  EXPECT_TRUE(hasError(r, 5, "ground_truth.planner", "expected a planner name"));
  EXPECT_TRUE(hasError(r, 7, "planner_params.Foo", "unknown planner \"Foo\"; expected one of"));
}

TEST(ConfigErrors, AnUnknownStateSpaceListsTheValidNames) {
  const auto r = parse(minimal("selected_state_space: SE4\n"));
  EXPECT_TRUE(hasError(r, 3, "selected_state_space",
                       "unknown state space \"SE4\"; expected one of SE2, SE3, DUBINS, REEDS"));
  const auto list = parse(minimal("state_spaces: [SE2, XYZ]\n"));
  EXPECT_TRUE(hasError(list, 3, "state_spaces[1]", "unknown state space \"XYZ\""));
}

TEST(ConfigErrors, AListGivenAsSelectedStateSpacePointsToStateSpaces) {
  const auto r = parse(minimal("selected_state_space: [SE2, SE3]\n"));
  EXPECT_TRUE(hasError(r, 3, "selected_state_space", "(use state_spaces: for a list), got a list"));
}

TEST(ConfigErrors, DuplicatePlannersAreRejectedEvenUnderAnAlias) {
  const auto r = parse("octomap_file: \"" + kMap + "\"\nselected_planners: [\"RRT*\", PRMstar, RRTstar]\n");
  EXPECT_TRUE(hasError(r, 2, "selected_planners[2]",
                       "duplicate planner RRTstar (already listed as selected_planners[0], line 2)"));
}

TEST(ConfigErrors, DuplicateStateSpacesAreRejected) {
  const auto r = parse(minimal("state_spaces:\n  - SE2\n  - se2\n"));
  EXPECT_TRUE(hasError(r, 5, "state_spaces[1]",
                       "duplicate state space SE2 (already listed as state_spaces[0], line 4)"));
}

TEST(ConfigErrors, SelectedStateSpaceAndStateSpacesTogetherAreRejected) {
  const auto r = parse(minimal("selected_state_space: SE2\nstate_spaces: [SE3]\n"));
  EXPECT_TRUE(hasError(r, 4, "state_spaces", "cannot be combined with selected_state_space (line 3)"));
}

TEST(ConfigErrors, AnEmptyPlannerListIsRejected) {
  const auto r = parse("octomap_file: \"" + kMap + "\"\nselected_planners: []\n");
  EXPECT_TRUE(hasError(r, 2, "selected_planners", "expected a non-empty list of planners"));
  const auto spaces = parse(minimal("state_spaces: []\n"));
  EXPECT_TRUE(hasError(spaces, 3, "state_spaces", "expected a non-empty list of state spaces"));
}

TEST(ConfigErrors, MissingRequiredKeysAreReported) {
  const auto r = parse("planner_timeout: 2\n");
  EXPECT_TRUE(hasError(r, 1, "octomap_file", "missing required key; expected the path of an OctoMap file"));
  EXPECT_TRUE(hasError(r, 1, "selected_planners", "missing required key; expected a non-empty list"));
  const auto empty = parse("# nothing here\n");
  EXPECT_TRUE(hasError(empty, 1, "octomap_file", "missing required key"));
}

TEST(ConfigErrors, AMapFileThatDoesNotExistIsReported) {
  const auto r = parse("selected_planners: [RRTstar]\noctomap_file: maps/none.bt\n");
  EXPECT_TRUE(hasError(r, 2, "octomap_file", "map file not found: /tmp/voxbench-configs/maps/none.bt"));
}

TEST(ConfigErrors, AnUnknownKeySuggestsTheClosestValidKey) {
  const auto r = parse(minimal("planner_timout: 1\nstate_space_boundaries: {}\nEpochs: 3\n"));
  EXPECT_TRUE(hasError(r, 3, "planner_timout", "unknown key; did you mean planner_timeout?"));
  EXPECT_TRUE(hasError(r, 4, "state_space_boundaries", "unknown key; did you mean state_space_boundries?"));
  EXPECT_TRUE(hasError(r, 5, "Epochs", "unknown key; did you mean epochs?"));
}

TEST(ConfigErrors, AnUnknownKeyFarFromEveryValidKeyGetsNoSuggestion) {
  const auto r = parse(minimal("frobnicate: 1\n"));
  const auto errors = errorsOf(r);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_TRUE(hasError(r, 3, "frobnicate", "unknown key"));
  EXPECT_EQ(errors[0].find("did you mean"), std::string::npos);
}

TEST(ConfigErrors, AnUnknownNestedKeyIsReportedWithItsFullPath) {
  const auto r =
      parse(minimal("robot_body_dimens: {x: 1, y: 1, z: 1, w: 2}\n"
                    "ground_truth:\n  planer: RRTstar\n"));
  EXPECT_TRUE(hasError(r, 3, "robot_body_dimens.w", "unknown key; did you mean x?"));
  EXPECT_TRUE(hasError(r, 5, "ground_truth.planer", "unknown key; did you mean planner?"));
}

TEST(ConfigErrors, PlannerParamValuesMustBeScalarsUnderAMap) {
  const auto r = parse(minimal("planner_params:\n  RRTstar:\n    range: [1, 2]\n  PRMstar: 3\n"));
  EXPECT_TRUE(
      hasError(r, 5, "planner_params.RRTstar.range", "expected a scalar parameter value, got a list"));
  EXPECT_TRUE(hasError(r, 6, "planner_params.PRMstar", "expected a map of parameter: value, got \"3\""));
}

TEST(ConfigErrors, ChoicesAcceptOnlyTheirKnownValues) {
  const auto r = parse(minimal("collision_checker: bullet\nisolation: thread\n"));
  EXPECT_TRUE(hasError(r, 3, "collision_checker", "expected one of fcl, voxel, got \"bullet\""));
  EXPECT_TRUE(hasError(r, 4, "isolation", "expected one of process, none, got \"thread\""));
}

TEST(ConfigErrors, DuplicateKeysAreReported) {
  const auto r = parse(minimal("epochs: 3\nepochs: 4\n"));
  EXPECT_TRUE(hasError(r, 4, "epochs", "duplicate key (first given at line 3)"));
}

TEST(ConfigErrors, ANonMapDocumentIsRejected) {
  const auto r = parse("- a\n- b\n");
  const auto errors = errorsOf(r);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("expected a map of configuration keys at the top level, got a list"),
            std::string::npos);
}

TEST(ConfigErrors, MalformedYamlIsReportedWithLineAndColumn) {
  const auto r = parse("planner_timeout: 1\nselected_planners: [RRTstar, PRMstar\nepochs: 3\n");
  const auto errors = errorsOf(r);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].rfind("configs/x.yaml:3:", 0), 0u) << errors[0];
  EXPECT_NE(errors[0].find("malformed YAML: "), std::string::npos) << errors[0];
}

TEST(ConfigErrors, SeveralErrorsAreReportedAtOnceInLineOrder) {
  const auto r = parse(
      "planner_timeout: -1\n"        // 1
      "selected_planners: [Nope]\n"  // 2
      "epochs: zero\n"               // 3
      "octomap_file: none.bt\n"      // 4
      "batch_sise: 2\n");            // 5
  const auto errors = errorsOf(r);
  ASSERT_EQ(errors.size(), 5u) << r.error().describe();
  EXPECT_EQ(r.error().message, "configs/x.yaml: 5 errors in the configuration");
  for (std::size_t i = 0; i < errors.size(); ++i) {
    EXPECT_EQ(errors[i].rfind(kSource + ":" + std::to_string(i + 1) + ":", 0), 0u) << errors[i];
  }
  EXPECT_TRUE(hasError(r, 5, "batch_sise", "did you mean batch_size?"));
}

// ---- files and paths ----

TEST(LoadConfig, RelativePathsResolveAgainstTheConfigsFolder) {
  TempDir dir;
  dir.write("maps/m.bt", "not really a map; the loader only checks that it exists");
  const fs::path file = dir.write("configs/bench.yaml",
                                  "octomap_file: ../maps/m.bt\nselected_planners: [RRTstar]\n"
                                  "results_output_file: out/r.db\n");
  const auto r = loadConfig(file);
  ASSERT_TRUE(r.ok()) << r.error().describe();
  EXPECT_EQ(r->octomapFile, (dir.path() / "maps/m.bt").lexically_normal());
  EXPECT_EQ(r->resultsOutputFile, (dir.path() / "configs/out/r.db").lexically_normal());
  EXPECT_EQ(r->sourceFile, file.lexically_normal());
}

TEST(LoadConfig, TheDefaultResultsFileSitsBesideTheConfig) {
  TempDir dir;
  const fs::path file = dir.write("c.yaml", minimal());
  const auto r = loadConfig(file);
  ASSERT_TRUE(r.ok()) << r.error().describe();
  EXPECT_EQ(r->resultsOutputFile, (dir.path() / "results.db").lexically_normal());
}

TEST(LoadConfig, ErrorsNameTheFileAsGiven) {
  TempDir dir;
  const fs::path file = dir.write("bad.yaml", minimal("epochs: 0\n"));
  const auto r = loadConfig(file);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, file.string() + ": 1 error in the configuration");
  ASSERT_EQ(r.error().details.size(), 1u);
  EXPECT_EQ(r.error().details[0],
            file.string() + ":3: epochs: expected an integer from 1 to 100000, got \"0\"");
}

TEST(ParseConfig, AStoredConfigReadsBackWhenItsMapHasMoved) {
  // A results database copied to another machine: its config names a map that is not there.
  const std::string text =
      "octomap_file: /nowhere/map.bt\nselected_planners: [RRTstar]\nrobot_body_dimens: {x: 1, y: 0.5, z: "
      "0.3}\n";
  EXPECT_FALSE(parseConfig(text, "db:vb_meta.config_yaml", "/").ok()) << "checked by default";
  const auto r = parseConfig(text, "db:vb_meta.config_yaml", "/", {.requireFiles = false});
  ASSERT_TRUE(r.ok()) << r.error().describe();
  EXPECT_EQ(r->octomapFile, "/nowhere/map.bt");
  EXPECT_DOUBLE_EQ(r->robotBody.y, 0.5);
}

TEST(LoadConfig, AMissingConfigFileIsAClearError) {
  TempDir dir;
  const auto r = loadConfig(dir.path() / "nope.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("nope.yaml: config file not found"), std::string::npos)
      << r.error().message;
}

// ---- toYaml ----

BenchmarkConfig richConfig() {
  auto r = parse(minimal(R"(planner_timeout: 2.5
interpolation_parameter: 50
octomap_voxel_size: 0.2
state_spaces: [REEDS, SE3]
min_turning_radius: 0.75
state_space_boundries: {minx: -100, maxx: 100, miny: -50, maxy: 50, minz: 0, maxz: 2, minyaw: -3.14, maxyaw: 3.14}
robot_body_dimens: {x: 1.2, y: 0.8, z: 0.4}
goal_tolerance: 0.1
min_euclidean_dist_start_to_goal: 85
epochs: 25
batch_size: 4
max_memory: 2048.5
results_output_file: "out dir/results: 1.db"
seed: 12345678901234
robot_z: -0.3
solvability_check: {planner: "PRM*", time: 10}
ground_truth: {planner: "RRT*", time: 500}
motion_check_resolution: 0.0125
planner_params:
  RRTstar: {range: 2.0, goal_bias: "0.05", delay_collision_checking: true}
  "Informed RRT*": {number_sampling_attempts: 100, note: "a: b # c"}
parallel_instances: 8
collision_checker: voxel
isolation: none
isolation_grace: 2.5
max_problem_attempts: 300
max_sample_attempts: 20000
)"));
  EXPECT_TRUE(r.ok()) << r.error().describe();
  return r.ok() ? *r : BenchmarkConfig{};
}

TEST(ToYaml, ParsingItsOutputGivesBackTheSameSettings) {
  const BenchmarkConfig c = richConfig();
  const std::string yaml = toYaml(c);
  const auto back = parseConfig(yaml, "resolved.yaml", "/somewhere/else");
  ASSERT_TRUE(back.ok()) << back.error().describe() << "\n" << yaml;
  EXPECT_TRUE(sameSettings(c, *back)) << yaml << "\n---\n" << toYaml(*back);
  EXPECT_EQ(back->resultsOutputFile, c.resultsOutputFile);
  EXPECT_EQ(toYaml(*back), yaml);
}

TEST(ToYaml, TheDefaultsRoundTrip) {
  const auto c = parse(minimal());
  ASSERT_TRUE(c.ok());
  const auto back = parse(toYaml(*c));
  ASSERT_TRUE(back.ok()) << back.error().describe() << "\n" << toYaml(*c);
  EXPECT_TRUE(sameSettings(*c, *back));
}

TEST(ToYaml, WritesEveryKeyWithCanonicalNamesAndAbsolutePaths) {
  TempDir dir;
  dir.write("m.bt", "x");
  const fs::path file = dir.write("c.yaml",
                                  "octomap_file: m.bt\nselected_planners: [\"FMT*\", APS]\n"
                                  "selected_state_space: DUBINS\n");
  const auto c = loadConfig(file);
  ASSERT_TRUE(c.ok()) << c.error().describe();
  const std::string yaml = toYaml(*c);
  for (const char* key : {"planner_timeout:",
                          "interpolation_parameter:",
                          "octomap_voxel_size:",
                          "state_spaces: [DUBINS]",
                          "selected_planners: [FMT, AnytimePathShortening]",
                          "min_turning_radius:",
                          "state_space_bounds:",
                          "minyaw:",
                          "robot_body_dimens:",
                          "goal_tolerance:",
                          "min_euclidean_dist_start_to_goal:",
                          "epochs:",
                          "batch_size:",
                          "max_memory:",
                          "results_output_file:",
                          "octomap_file:",
                          "seed:",
                          "robot_z:",
                          "solvability_check:",
                          "ground_truth:",
                          "motion_check_resolution:",
                          "planner_params:",
                          "parallel_instances:",
                          "collision_checker: voxel",
                          "isolation: process",
                          "isolation_grace:",
                          "max_problem_attempts:",
                          "max_sample_attempts:"}) {
    EXPECT_NE(yaml.find(key), std::string::npos) << key << " missing from\n" << yaml;
  }
  EXPECT_NE(yaml.find((dir.path() / "m.bt").lexically_normal().string()), std::string::npos) << yaml;
  EXPECT_NE(yaml.find((dir.path() / "results.db").lexically_normal().string()), std::string::npos);
  EXPECT_EQ(yaml.find("selected_state_space"), std::string::npos);
  EXPECT_EQ(yaml.find("octomap_topic"), std::string::npos);
}

}  // namespace
}  // namespace voxbench::config
