// PlanarNeighbors against OMPL's own structures: the same answers as NearestNeighborsLinear
// (nearest under NearestRule::Exact, nearestK, nearestR, list, size after add, remove and clear)
// and NearestNeighborsSqrtApprox (nearest under NearestRule::SqrtApprox), element for element and
// in the same order, on random SE2, Dubins and Reeds-Shepp states, with and without ties; the
// Euclidean bound under every space's distance; far fewer distances computed; and planners that
// grow the same tree from the same seed with either structure.
//
// The planner runs take VOXBENCH_NN_ITERATIONS iterations (default 300): with more, callgrind
// compares the two structures' instruction counts per run (one child process per run).
#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/datastructures/NearestNeighborsSqrtApprox.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/RRTXstatic.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/sst/SST.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "../support/synthetic_map.hpp"
#include "nearest/install.hpp"
#include "nearest/planar_neighbors.hpp"
#include "voxbench/bench/isolate.hpp"
#include "voxbench/bench/trial.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/planning/planners.hpp"
#include "voxbench/planning/space.hpp"

namespace voxbench {
namespace {
namespace ob = ompl::base;
namespace og = ompl::geometric;
using config::SpaceType;
using planning::NearestRule;
using planning::PlanarNeighbors;

constexpr SpaceType kPlanar[] = {SpaceType::SE2, SpaceType::Dubins, SpaceType::Reeds};

config::BenchmarkConfig smallConfig() {
  config::BenchmarkConfig c;
  c.bounds = {-9, 9, -9, 9, 0.3, 1.7, -M_PI, M_PI};
  c.robotBody = {1.0, 0.6, 0.4};
  c.robotZ = 1.0;
  c.minTurningRadius = 1.0;
  c.goalTolerance = 0.2;
  return c;
}

// The test's element: what a planner's Motion is to the structure (a pointer with a state).
struct Node {
  ob::State* state = nullptr;
};

// A space of `type` with its states; no map, no RNG (states come from std::mt19937).
class States {
 public:
  explicit States(SpaceType type) {
    if (type == SpaceType::Dubins) {
      space_ = std::make_shared<ob::DubinsStateSpace>(1.5);
    } else if (type == SpaceType::Reeds) {
      space_ = std::make_shared<ob::ReedsSheppStateSpace>(1.5);
    } else {
      space_ = std::make_shared<ob::SE2StateSpace>();
    }
    ob::RealVectorBounds b(2);
    b.setLow(-20);
    b.setHigh(20);
    space_->as<ob::SE2StateSpace>()->setBounds(b);
    space_->setup();
  }
  States(const States&) = delete;
  States& operator=(const States&) = delete;
  ~States() {
    for (auto& n : nodes_) space_->freeState(n->state);
  }

  Node* make(double x, double y, double yaw) {
    auto n = std::make_unique<Node>();
    n->state = space_->allocState();
    auto* s = n->state->as<ob::SE2StateSpace::StateType>();
    s->setXY(x, y);
    s->setYaw(yaw);
    nodes_.push_back(std::move(n));
    return nodes_.back().get();
  }
  Node* copy(const Node* from) {
    Node* n = make(0, 0, 0);
    space_->copyState(n->state, from->state);
    return n;
  }
  double distance(const Node* a, const Node* b) const { return space_->distance(a->state, b->state); }
  ompl::NearestNeighbors<Node*>::DistanceFunction function() const {
    return [this](Node* const& a, Node* const& b) { return distance(a, b); };
  }

 private:
  ob::StateSpacePtr space_;
  std::vector<std::unique_ptr<Node>> nodes_;
};

std::string name(SpaceType t) {
  return std::string(config::spaceName(t));
}

// Random operations on both structures, every answer compared. `pick` makes a state: spread out,
// or drawn from a small set of positions and yaws so that equal distances are common.
template <NearestRule kRule, typename Reference>
void compareOn(SpaceType type, bool ties, unsigned seed, int operations) {
  States states(type);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Node*> pool;
  const auto pick = [&]() -> Node* {
    if (ties) {
      if (!pool.empty() && u(rng) < 0.3) return states.copy(pool[rng() % pool.size()]);  // the same state
      const double x = std::floor(u(rng) * 6) - 3, y = std::floor(u(rng) * 6) - 3;
      return states.make(x, y, (std::floor(u(rng) * 4) - 2) * M_PI / 2);
    }
    // Mostly spread over 40 m; some clustered within a turning radius.
    const double scale = u(rng) < 0.2 ? 2.0 : 40.0;
    return states.make((u(rng) - 0.5) * scale, (u(rng) - 0.5) * scale, (u(rng) * 2 - 1) * M_PI);
  };
  PlanarNeighbors<Node*, kRule> fast;
  Reference ref;
  fast.setDistanceFunction(states.function());
  ref.setDistanceFunction(states.function());
  std::vector<Node*> in, a, b;
  for (int op = 0; op < operations; ++op) {
    const std::string at = name(type) + (ties ? " with ties" : "") + ", operation " + std::to_string(op);
    const double r = u(rng);
    if (r < 0.35 || in.empty()) {
      Node* n = pick();
      pool.push_back(n);
      fast.add(n);
      ref.add(n);
      in.push_back(n);
    } else if (r < 0.40) {
      std::vector<Node*> batch;
      for (int i = 0; i < 5; ++i) batch.push_back(pick());
      pool.insert(pool.end(), batch.begin(), batch.end());
      fast.add(batch);
      ref.add(batch);
      in.insert(in.end(), batch.begin(), batch.end());
    } else if (r < 0.46) {
      // An element that is in (sometimes one added twice), or one that is not.
      Node* n = u(rng) < 0.8 ? in[rng() % in.size()] : pick();
      ASSERT_EQ(fast.remove(n), ref.remove(n)) << at;
      if (u(rng) < 0.1) {
        fast.add(n);
        ref.add(n);
      }
    } else if (r < 0.462) {
      fast.clear();
      ref.clear();
      in.clear();
    } else {
      Node* q = u(rng) < 0.2 && !pool.empty() ? pool[rng() % pool.size()] : pick();
      if (fast.size() > 0) {
        ASSERT_EQ(fast.nearest(q), ref.nearest(q)) << at;
      }
      const std::size_t k = rng() % 40;
      fast.nearestK(q, k, a);
      ref.nearestK(q, k, b);
      ASSERT_EQ(a, b) << at << ": nearestK, k " << k << ", " << fast.size() << " elements";
      const double radius = u(rng) * (u(rng) < 0.5 ? 4.0 : 15.0);
      fast.nearestR(q, radius, a);
      ref.nearestR(q, radius, b);
      ASSERT_EQ(a, b) << at << ": nearestR, radius " << radius;
    }
    ASSERT_EQ(fast.size(), ref.size()) << at;
    if (op % 50 == 0) {
      fast.list(a);
      ref.list(b);
      ASSERT_EQ(a, b) << at << ": list";
    }
  }
}

TEST(PlanarNeighbors, AnswersAsTheLinearSearchDoesOnRandomStates) {
  for (SpaceType t : kPlanar) {
    compareOn<NearestRule::Exact, ompl::NearestNeighborsLinear<Node*>>(t, false, 1u, 1200);
    if (HasFatalFailure()) return;
  }
}

TEST(PlanarNeighbors, AnswersAsTheLinearSearchDoesWhenDistancesTie) {
  for (SpaceType t : kPlanar) {
    compareOn<NearestRule::Exact, ompl::NearestNeighborsLinear<Node*>>(t, true, 3u, 1200);
    if (HasFatalFailure()) return;
  }
}

TEST(PlanarNeighbors, SqrtApproxRuleAnswersAsOmplsSqrtApproxDoes) {
  for (SpaceType t : kPlanar) {
    for (bool ties : {false, true}) {
      compareOn<NearestRule::SqrtApprox, ompl::NearestNeighborsSqrtApprox<Node*>>(t, ties, 4u, 1200);
      if (HasFatalFailure()) return;
    }
  }
}

TEST(PlanarNeighbors, EverySpacesDistanceIsAtLeastTheEuclideanDistanceOfThePositions) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (SpaceType t : kPlanar) {
    States states(t);
    for (int i = 0; i < 20000; ++i) {
      // Far, near and nearly in line (a straight curve, where the length is the chord).
      const double scale = i % 3 == 0 ? 20.0 : i % 3 == 1 ? 0.01 : 5.0;
      Node* a = states.make(u(rng) * scale, u(rng) * scale, u(rng) * M_PI);
      const double yaw = a->state->as<ob::SE2StateSpace::StateType>()->getYaw();
      const double len = std::abs(u(rng)) * scale;
      Node* b = i % 3 == 2
                    ? states.make(a->state->as<ob::SE2StateSpace::StateType>()->getX() + len * std::cos(yaw),
                                  a->state->as<ob::SE2StateSpace::StateType>()->getY() + len * std::sin(yaw),
                                  yaw + 1e-12 * u(rng))
                    : states.make(u(rng) * scale, u(rng) * scale, u(rng) * M_PI);
      const auto* sa = a->state->as<ob::SE2StateSpace::StateType>();
      const auto* sb = b->state->as<ob::SE2StateSpace::StateType>();
      const double dx = sa->getX() - sb->getX(), dy = sa->getY() - sb->getY();
      const double euclid = std::sqrt(dx * dx + dy * dy) * (1.0 - 1e-9);
      ASSERT_GE(states.distance(a, b), euclid) << name(t) << " pair " << i;
      ASSERT_GE(states.distance(b, a), euclid) << name(t) << " pair " << i;
    }
  }
}

TEST(PlanarNeighbors, ComputesFarFewerDistancesThanTheLinearSearch) {
  for (SpaceType t : kPlanar) {
    States states(t);
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> u(-18.0, 18.0);
    PlanarNeighbors<Node*, NearestRule::Exact> nn;
    std::uint64_t linear = 0;
    nn.setDistanceFunction(states.function());
    ompl::NearestNeighborsLinear<Node*> ref;
    ref.setDistanceFunction([&](Node* const& a, Node* const& b) {
      ++linear;
      return states.distance(a, b);
    });
    for (int i = 0; i < 2000; ++i) {
      Node* n = states.make(u(rng), u(rng), u(rng) / 18.0 * M_PI);
      nn.add(n);
      ref.add(n);
    }
    std::vector<Node*> out;
    constexpr int kQueries = 50;
    for (int i = 0; i < kQueries; ++i) {
      Node* q = states.make(u(rng), u(rng), u(rng) / 18.0 * M_PI);
      nn.nearestK(q, 25, out);
      ref.nearestK(q, 25, out);
      static_cast<void>(nn.nearest(q));
      nn.nearestR(q, 3.0, out);
    }
    const double perQuery = static_cast<double>(nn.distanceCalls()) / kQueries;
    // Linear's partial_sort computes two distances a comparison: about 2 n log2(k) a query.
    EXPECT_LT(perQuery, 400.0) << name(t) << ": nearest + nearestK(25) + nearestR(3 m) in 2000 states";
    EXPECT_GT(static_cast<double>(linear) / kQueries, 10 * perQuery) << name(t);
  }
}

// --- planners: the same tree from the same seed with OMPL's default structure and with ours ---

int plannerIterations() {
  const char* env = std::getenv("VOXBENCH_NN_ITERATIONS");
  return env != nullptr && std::atoi(env) > 0 ? std::atoi(env) : 300;
}

ob::PlannerPtr makeRaw(const std::string& planner, const ob::SpaceInformationPtr& si) {
  if (planner == "RRTstar") return std::make_shared<og::RRTstar>(si);
  if (planner == "InformedRRTstar") return std::make_shared<og::InformedRRTstar>(si);
  if (planner == "RRTsharp") return std::make_shared<og::RRTsharp>(si);
  if (planner == "RRTXstatic") return std::make_shared<og::RRTXstatic>(si);
  if (planner == "LBTRRT") return std::make_shared<og::LBTRRT>(si);
  if (planner == "SST") return std::make_shared<og::SST>(si);
  if (planner == "FMT") return std::make_shared<og::FMT>(si);
  return nullptr;
}

// The structure a planner run uses: OMPL's default, NearestNeighborsLinear, or ours.
enum class Structure { Default, Linear, Ours };

// The OMPL structure whose answers ours reproduces, ties included: Linear in the metric spaces
// (where OMPL's default, GNAT, orders equal distances its own way), the default in Dubins.
Structure reference(SpaceType t) {
  return t == SpaceType::Dubins ? Structure::Default : Structure::Linear;
}

// In a fresh child seeded alike: `iterations` of `planner` with `structure`, and every state of its
// graph and of its solution in hexadecimal floating point.
std::string growTree(const std::string& planner, SpaceType type, Structure structure, int iterations,
                     const collision::CollisionChecker& checker, double resolution) {
  const bench::ChildOutcome out = bench::runInChild(
      [&]() -> std::string {
        ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
        if (!bench::seedOmpl(42)) return "an OMPL RNG existed before the seed";
        config::BenchmarkConfig cfg = smallConfig();
        auto ctx = planning::makeContext(type, cfg, checker, resolution);
        ob::PlannerPtr p = makeRaw(planner, ctx->si);
        // Plain SE2 keeps OMPL's GNAT in makePlanner(); the exact rule is tested there all the same.
        if (structure == Structure::Ours && !planning::installPlanarNeighbors(*p) &&
            (type != SpaceType::SE2 || !planning::installNeighbors<planning::PlanarNeighborsExact>(*p))) {
          return "not installed";
        }
        if (structure == Structure::Linear && !planning::installNeighbors<ompl::NearestNeighborsLinear>(*p)) {
          return "not installed";
        }
        if (planner == "FMT") p->params().setParam("num_samples", std::to_string(iterations));
        auto pdef = std::make_shared<ob::ProblemDefinition>(ctx->si);
        ob::ScopedState<> start(ctx->space), goal(ctx->space);
        planning::setPose(*ctx, {-6, -6, 1.0, 0, 0, 0}, start.get());
        planning::setPose(*ctx, {6, 6, 1.0, 0, 0, M_PI / 2}, goal.get());
        pdef->setStartAndGoalStates(start, goal, cfg.goalTolerance);
        pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(ctx->si));
        p->setProblemDefinition(pdef);
        p->setup();
        int asked = 0;  // RRT* and the others ask once an iteration
        p->solve(ob::PlannerTerminationCondition([&asked, iterations] { return asked++ >= iterations; }));
        std::string s;
        const auto put = [&](const ob::State* st) {
          const auto* se2 = st->as<ob::SE2StateSpace::StateType>();
          char b[96];
          std::snprintf(b, sizeof b, "%a %a %a\n", se2->getX(), se2->getY(), se2->getYaw());
          s += b;
        };
        ob::PlannerData data(ctx->si);
        p->getPlannerData(data);
        s += "vertices " + std::to_string(data.numVertices()) + " edges " + std::to_string(data.numEdges()) +
             "\n";
        for (unsigned i = 0; i < data.numVertices(); ++i) put(data.getVertex(i).getState());
        if (pdef->hasSolution()) {
          s += "solution\n";
          for (const ob::State* st : pdef->getSolutionPath()->as<og::PathGeometric>()->getStates()) put(st);
        }
        return s;
      },
      {120.0, 0.0});
  if (out.kind != bench::ChildOutcome::Kind::Ok) return "child: " + out.message;
  return out.payload;
}

class PlannersWithPlanarNeighbors : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    dir_ = new testing::TempDir();
    auto loaded = env::loadMap(testing::writeBt(testing::wallWithGap(), *dir_ / "wall.bt"));
    ASSERT_TRUE(loaded.ok()) << loaded.error().describe();
    map_ = new env::Map(std::move(loaded.value()));
    auto checker = collision::makeChecker("voxel", *map_, smallConfig().robotBody);
    ASSERT_TRUE(checker.ok()) << checker.error().describe();
    checker_ = checker.value().release();
  }
  static void TearDownTestSuite() {
    delete checker_;
    delete map_;
    delete dir_;
  }
  static void expectSameTree(const std::string& planner, SpaceType type, int iterations) {
    const std::string at =
        planner + " in " + name(type) + " after " + std::to_string(iterations) + " iterations";
    const std::string ompl =
        growTree(planner, type, reference(type), iterations, *checker_, map_->resolution());
    const std::string ours =
        growTree(planner, type, Structure::Ours, iterations, *checker_, map_->resolution());
    ASSERT_EQ(ompl.rfind("vertices ", 0), 0u) << at << ": " << ompl;
    EXPECT_GT(std::count(ompl.begin(), ompl.end(), '\n'), 20) << at << ": a graph";
    EXPECT_TRUE(ompl == ours) << at << ": the graphs differ (" << ompl.substr(0, ompl.find('\n')) << " / "
                              << ours.substr(0, ours.find('\n')) << ")";
  }
  static testing::TempDir* dir_;
  static env::Map* map_;
  static collision::CollisionChecker* checker_;
};
testing::TempDir* PlannersWithPlanarNeighbors::dir_ = nullptr;
env::Map* PlannersWithPlanarNeighbors::map_ = nullptr;
collision::CollisionChecker* PlannersWithPlanarNeighbors::checker_ = nullptr;

TEST_F(PlannersWithPlanarNeighbors, RrtStarGrowsTheSameTreeFromTheSameSeedInEveryPlanarSpace) {
  for (SpaceType t : kPlanar) expectSameTree("RRTstar", t, plannerIterations());
}

TEST_F(PlannersWithPlanarNeighbors, TheOtherInstalledPlannersGrowTheSameGraphFromTheSameSeed) {
  for (const char* p : {"InformedRRTstar", "RRTsharp", "RRTXstatic", "SST", "FMT"}) {
    for (SpaceType t : {SpaceType::Dubins, SpaceType::Reeds}) expectSameTree(p, t, plannerIterations() / 2);
  }
  // LBT-RRT aborts in OMPL 1.5.2 on some Dubins and Reeds-Shepp problems (planning_test.cpp).
  expectSameTree("LBTRRT", SpaceType::SE2, plannerIterations() / 2);
}

// Counts the queries of every instance (a planner's structure is out of reach once installed).
int queries = 0;
template <typename T>
struct Counted : ompl::NearestNeighborsLinear<T> {
  T nearest(const T& d) const override {
    ++queries;
    return ompl::NearestNeighborsLinear<T>::nearest(d);
  }
  void nearestK(const T& d, std::size_t k, std::vector<T>& nbh) const override {
    ++queries;
    ompl::NearestNeighborsLinear<T>::nearestK(d, k, nbh);
  }
  void nearestR(const T& d, double r, std::vector<T>& nbh) const override {
    ++queries;
    ompl::NearestNeighborsLinear<T>::nearestR(d, r, nbh);
  }
};

TEST_F(PlannersWithPlanarNeighbors, PlannersQueryTheInstalledStructureAfterTheirSetup) {
  config::BenchmarkConfig cfg = smallConfig();
  auto ctx = planning::makeContext(SpaceType::Dubins, cfg, *checker_, map_->resolution());
  for (const char* name : {"RRTstar", "InformedRRTstar", "RRTsharp", "RRTXstatic", "LBTRRT", "SST", "FMT"}) {
    ob::PlannerPtr p = makeRaw(name, ctx->si);
    ASSERT_TRUE(planning::installNeighbors<Counted>(*p)) << name;
    if (std::string(name) == "FMT") p->params().setParam("num_samples", "50");
    auto pdef = std::make_shared<ob::ProblemDefinition>(ctx->si);
    ob::ScopedState<> start(ctx->space), goal(ctx->space);
    planning::setPose(*ctx, {-6, -6, 1.0, 0, 0, 0}, start.get());
    planning::setPose(*ctx, {-3, -6, 1.0, 0, 0, 0}, goal.get());
    pdef->setStartAndGoalStates(start, goal, cfg.goalTolerance);
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(ctx->si));
    p->setProblemDefinition(pdef);
    p->setup();
    queries = 0;
    int asked = 0;
    p->solve(ob::PlannerTerminationCondition([&asked] { return asked++ >= 50; }));
    EXPECT_GT(queries, 0) << name;
  }
}

TEST_F(PlannersWithPlanarNeighbors, MakePlannerInstallsThemInTheCurveSpacesOnly) {
  const config::BenchmarkConfig cfg = smallConfig();
  for (SpaceType t : {SpaceType::SE2, SpaceType::SE3, SpaceType::Dubins, SpaceType::Reeds}) {
    auto ctx = planning::makeContext(t, cfg, *checker_, map_->resolution());
    for (const char* p : {"RRTstar", "FMT", "PRMstar", "BITstar", "AITstar"}) {
      auto made = planning::makePlanner(p, ctx->si, cfg);
      ASSERT_TRUE(made.ok());
      const bool curve = t == SpaceType::Dubins || t == SpaceType::Reeds;
      const bool expected = (std::string(p) == "RRTstar" || std::string(p) == "FMT") && curve;
      EXPECT_EQ(planning::installPlanarNeighbors(*made.value()), expected) << p << " in " << name(t);
    }
  }
}

}  // namespace
}  // namespace voxbench
