#include "voxbench/planning/planners.hpp"

#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>

#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/datastructures/NearestNeighborsSqrtApprox.h>
#include <ompl/geometric/planners/AnytimePathShortening.h>
#include <ompl/geometric/planners/cforest/CForest.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/prm/SPARS.h>
#include <ompl/geometric/planners/prm/SPARStwo.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/RRTXstatic.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/sst/SST.h>

#include "nearest/install.hpp"
#include "nearest/planar_neighbors.hpp"
#include "voxbench/config/planner_names.hpp"

namespace voxbench::planning {
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

std::map<std::string, PlannerFactory>& extraPlanners() {
  static std::map<std::string, PlannerFactory> m;
  return m;
}
std::mutex& extraMutex() {
  static std::mutex m;
  return m;
}

ob::PlannerPtr construct(const std::string& name, const ob::SpaceInformationPtr& si, int instances) {
  ob::PlannerPtr made = [&]() -> ob::PlannerPtr {
    if (name == "PRMstar") return std::make_shared<og::PRMstar>(si);
    if (name == "LazyPRMstar") return std::make_shared<og::LazyPRMstar>(si);
    if (name == "RRTstar") return std::make_shared<og::RRTstar>(si);
    if (name == "RRTsharp") return std::make_shared<og::RRTsharp>(si);
    if (name == "RRTXstatic") return std::make_shared<og::RRTXstatic>(si);
    if (name == "InformedRRTstar") return std::make_shared<og::InformedRRTstar>(si);
    if (name == "BITstar") return std::make_shared<og::BITstar>(si);
    if (name == "ABITstar") return std::make_shared<og::ABITstar>(si);
    if (name == "AITstar") return std::make_shared<og::AITstar>(si);
    if (name == "LBTRRT") return std::make_shared<og::LBTRRT>(si);
    if (name == "SST") return std::make_shared<og::SST>(si);
    if (name == "SPARS") return std::make_shared<og::SPARS>(si);
    if (name == "SPARStwo") return std::make_shared<og::SPARStwo>(si);
    if (name == "FMT") return std::make_shared<og::FMT>(si);
    if (name == "CForest") {
      // CForest hands its problem definition to instances when they are added, so instances
      // added now (before setProblemDefinition) would plan without one and throw in their
      // threads. Its setup() adds num_threads RRT* instances once the problem is set.
      auto p = std::make_shared<og::CForest>(si);
      p->setNumThreads(static_cast<unsigned int>(instances));
      return p;
    }
    if (name == "AnytimePathShortening") {
      auto p = std::make_shared<og::AnytimePathShortening>(si);
      for (int i = 0; i < instances; ++i) {
        ob::PlannerPtr rrt = std::make_shared<og::RRTstar>(si);
        installPlanarNeighbors(*rrt);
        p->addPlanner(rrt);
      }
      return p;
    }
    return nullptr;
  }();
  if (made) {
    installPlanarNeighbors(*made);
    return made;
  }
  std::lock_guard lock(extraMutex());
  auto it = extraPlanners().find(name);
  if (it != extraPlanners().end()) return it->second(si);
  return nullptr;
}

std::string paramNames(const ob::Planner& planner) {
  std::vector<std::string> names;
  planner.params().getParamNames(names);
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

// "" when `value` fits OMPL's range suggestion ("lo:step:hi" for numbers, "0,1" for booleans),
// else what was expected. Numbers below `lo` are refused; above `hi` only when hi <= 1 (a
// probability or fraction: goal_bias), since OMPL's upper suggestions are often just typical.
std::string outsideRange(const std::string& value, const std::string& range) {
  if (range == "0,1") {
    return value == "0" || value == "1" || value == "true" || value == "false"
               ? ""
               : "expected a boolean (0, 1, true, false)";
  }
  const auto c1 = range.find(':'), c2 = range.rfind(':');
  if (c1 == std::string::npos || c1 == c2) return "";
  char* end = nullptr;
  const double lo = std::strtod(range.c_str(), &end);
  const double hi = std::strtod(range.c_str() + c2 + 1, nullptr);
  const double v = std::strtod(value.c_str(), &end);
  if (end == value.c_str() || *end != '\0' || !std::isfinite(v)) return "expected a number";
  if (v < lo || (hi <= 1.0 && v > hi)) {
    return "expected a number " + (hi <= 1.0
                                       ? "in [" + range.substr(0, c1) + ", " + range.substr(c2 + 1) + "]"
                                       : ">= " + range.substr(0, c1));
  }
  return "";
}

// Applies the overrides for `name`; appends one message per problem to `errors`.
void applyParams(const config::BenchmarkConfig& config, const std::string& name, ob::Planner& planner,
                 std::vector<std::string>& errors) {
  auto it = config.plannerParams.find(name);
  if (it == config.plannerParams.end()) return;
  const std::string file = config.sourceFile.empty() ? std::string("<config>") : config.sourceFile.string();
  for (const config::ParamOverride& p : it->second) {
    const std::string where = file + ":" + std::to_string(p.line) + ": planner_params." + name + "." + p.name;
    if (!planner.params().hasParam(p.name)) {
      errors.push_back(where + ": " + name + " has no parameter '" + p.name +
                       "' (valid: " + paramNames(planner) + ")");
      continue;
    }
    const std::string range = planner.params()[p.name].getRangeSuggestion();
    if (auto why = outsideRange(p.value, range); !why.empty()) {
      errors.push_back(where + ": invalid value '" + p.value + "' for " + name + "'s parameter " + p.name +
                       ": " + why);
      continue;
    }
    bool set = false;
    try {  // OMPL's ParamSet throws on text it cannot convert
      set = planner.params().setParam(p.name, p.value);
    } catch (const std::exception&) {
      set = false;
    }
    if (!set)
      errors.push_back(where + ": invalid value '" + p.value + "' for " + name + "'s parameter " + p.name);
  }
}

}  // namespace

core::Result<ob::PlannerPtr> makePlanner(const std::string& name, const ob::SpaceInformationPtr& si,
                                         const config::BenchmarkConfig& config) {
  ob::PlannerPtr planner = construct(name, si, config.parallelInstances);
  if (!planner) {
    std::string valid;
    for (const auto& n : config::plannerNames()) valid += (valid.empty() ? "" : ", ") + n;
    return core::Error{"unknown planner '" + name + "' (valid: " + valid + ")"};
  }
  std::vector<std::string> errors;
  applyParams(config, name, *planner, errors);
  if (!errors.empty()) return core::Error{"invalid planner_params", errors};
  return planner;
}

core::Status validatePlannerParams(const config::BenchmarkConfig& config, const ob::SpaceInformationPtr& si) {
  std::vector<std::string> errors;
  for (const auto& [name, overrides] : config.plannerParams) {
    ob::PlannerPtr planner = construct(name, si, 1);
    if (!planner) {
      errors.push_back("planner_params." + name + ": unknown planner");
      continue;
    }
    applyParams(config, name, *planner, errors);
  }
  if (errors.empty()) return {};
  const std::string file = config.sourceFile.empty() ? std::string("<config>") : config.sourceFile.string();
  return core::Error{file + ": " + std::to_string(errors.size()) + " error(s) in planner_params", errors};
}

bool installPlanarNeighbors(ob::Planner& planner) {
  const ob::StateSpacePtr& space = planner.getSpaceInformation()->getStateSpace();
  if (planner.getSpecs().multithreaded) return false;
  // OMPL's SelfConfig gives Reeds-Shepp (metric for OMPL) GNAT, whose answers are Linear's but for
  // the order among equal distances, and Dubins NearestNeighborsSqrtApprox. Plain SE2 keeps GNAT:
  // its distance is cheap and RRT*'s k nearest are hundreds, so the grid saves nothing there.
  if (dynamic_cast<const ob::ReedsSheppStateSpace*>(space.get()) != nullptr) {
    return installNeighbors<PlanarNeighborsExact>(planner);
  }
  if (dynamic_cast<const ob::DubinsStateSpace*>(space.get()) != nullptr) {
    return installNeighbors<PlanarNeighborsSqrtApprox>(planner);
  }
  return false;
}

bool installOmplNeighbors(ob::Planner& planner) {
  if (planner.getSpecs().multithreaded) return false;
  if (planner.getSpaceInformation()->getStateSpace()->isMetricSpace()) {
    return installNeighbors<ompl::NearestNeighborsGNATNoThreadSafety>(planner);
  }
  return installNeighbors<ompl::NearestNeighborsSqrtApprox>(planner);
}

void registerExtraPlanner(const std::string& name, PlannerFactory factory) {
  {
    std::lock_guard lock(extraMutex());
    extraPlanners()[name] = std::move(factory);
  }
  config::registerExtraPlannerName(name);
}

}  // namespace voxbench::planning
