#include "voxbench/bench/debug_planner.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>
#include <vector>

#include <ompl/base/GenericParam.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/PathGeometric.h>

#include "voxbench/planning/planners.hpp"

namespace voxbench::bench {
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

constexpr Fault kFaults[] = {Fault::None,   Fault::Segfault, Fault::Abort,
                             Fault::Assert, Fault::Hang,     Fault::Oom};

// The `fault` parameter: a string that must name a Fault (OMPL's SpecificParam<std::string>
// would accept any text).
class FaultParam final : public ob::GenericParam {
 public:
  explicit FaultParam(DebugFaultPlanner& planner) : ob::GenericParam("fault"), planner_(planner) {
    setRangeSuggestion("none,segfault,abort,assert,hang,oom");
  }
  bool setValue(const std::string& value) override {
    const auto fault = parseFault(value);
    if (!fault) return false;
    planner_.setFault(*fault);
    return true;
  }
  std::string getValue() const override { return std::string(faultName(planner_.fault())); }

 private:
  DebugFaultPlanner& planner_;
};

[[noreturn]] void segfault() {
  int* volatile p = nullptr;  // volatile: the compiler cannot turn the store into a trap (SIGILL)
  *p = 42;
  std::raise(SIGSEGV);
  std::abort();
}

// What a failed assert() prints (glibc's format), then the abort, whether or not NDEBUG is set.
[[noreturn]] void failAssertion() {
  std::fprintf(stderr, "voxbench: %s:%d: %s: Assertion `%s' failed.\n", __FILE__, __LINE__, __func__,
               "the debug planner asserts");
  std::fflush(stderr);
  std::abort();
}

[[noreturn]] void hang() {
  for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(50));
}

[[noreturn]] void exhaustMemory() {
  constexpr std::size_t kBlock = 16u << 20;
  std::vector<std::unique_ptr<char[]>> blocks;
  for (;;) {
    // Under the cap (RLIMIT_AS: address space) the isolation's new-handler ends the child. Only
    // one byte per block is touched: faulting every page in costs seconds on slow VMs.
    blocks.emplace_back(new char[kBlock]);
    static_cast<volatile char*>(blocks.back().get())[0] = 1;
  }
}

}  // namespace

std::string_view faultName(Fault fault) noexcept {
  switch (fault) {
    case Fault::None:
      return "none";
    case Fault::Segfault:
      return "segfault";
    case Fault::Abort:
      return "abort";
    case Fault::Assert:
      return "assert";
    case Fault::Hang:
      return "hang";
    case Fault::Oom:
      return "oom";
  }
  return "none";
}

std::optional<Fault> parseFault(std::string_view name) noexcept {
  for (Fault f : kFaults) {
    if (faultName(f) == name) return f;
  }
  return std::nullopt;
}

DebugFaultPlanner::DebugFaultPlanner(const ob::SpaceInformationPtr& si, const std::string& name, Fault fault)
    : ob::Planner(si, name), fault_(fault) {
  specs_.approximateSolutions = false;
  specs_.optimizingPaths = false;
  params_.add(std::make_shared<FaultParam>(*this));
  declareParam<int>("allocate_mb", this, &DebugFaultPlanner::setAllocateMb, &DebugFaultPlanner::allocateMb,
                    "0:1:4096");
}

ob::PlannerStatus DebugFaultPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  switch (fault_) {
    case Fault::Segfault:
      segfault();
    case Fault::Abort:
      std::abort();
    case Fault::Assert:
      failAssertion();
    case Fault::Hang:
      hang();
    case Fault::Oom:
      exhaustMemory();
    case Fault::None:
      break;
  }
  // Memory the run holds until it returns, every page touched: a known amount for the memory column.
  std::vector<char> held(static_cast<std::size_t>(allocateMb_) << 20);
  for (std::size_t i = 0; i < held.size(); i += 4096) static_cast<volatile char*>(held.data())[i] = 1;
  const ob::State* start = pis_.nextStart();
  const ob::State* goal = pis_.nextGoal(ptc);
  if (start == nullptr) return ob::PlannerStatus::INVALID_START;
  if (goal == nullptr) return ob::PlannerStatus::INVALID_GOAL;
  if (si_->isValid(start) && si_->isValid(goal) && si_->checkMotion(start, goal)) {
    auto path = std::make_shared<og::PathGeometric>(si_, start, goal);
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
  }
  while (!ptc) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return ob::PlannerStatus::TIMEOUT;
}

void registerDebugPlanners() {
  struct Named {
    const char* name;
    Fault fault;
  };
  static constexpr Named kPlanners[] = {
      {"DebugFaultPlanner", Fault::None}, {"DebugSegfault", Fault::Segfault}, {"DebugAbort", Fault::Abort},
      {"DebugAssert", Fault::Assert},     {"DebugHang", Fault::Hang},         {"DebugOom", Fault::Oom}};
  for (const Named& p : kPlanners) {
    const std::string name = p.name;
    const Fault fault = p.fault;
    planning::registerExtraPlanner(name, [name, fault](const ob::SpaceInformationPtr& si) -> ob::PlannerPtr {
      return std::make_shared<DebugFaultPlanner>(si, name, fault);
    });
  }
}

}  // namespace voxbench::bench
