#pragma once
// voxbench::bench debug planners: a test-only OMPL planner that fails on purpose, to prove that
// process isolation records a crashing, hanging or memory-hungry planner and goes on.
//
// Index:
//   Fault                  - what the planner does in solve().
//   DebugFaultPlanner      - the ompl::base::Planner; its ParamSet parameter `fault` picks the fault.
//   registerDebugPlanners() - makes the debug planners known to the registry and the config.
//
// Nothing is registered unless registerDebugPlanners() is called: the app calls it only when the
// environment variable VOXBENCH_DEBUG_PLANNERS=1 is set; tests call it directly.
#include <optional>
#include <string>
#include <string_view>

#include <ompl/base/Planner.h>

namespace voxbench::bench {

/// What DebugFaultPlanner::solve() does. Segfault, Abort, Assert, Hang and Oom never return.
enum class Fault {
  None,      // returns the straight start-goal path if its motion is valid, else Timeout at the limit
  Segfault,  // writes through a null pointer (SIGSEGV)
  Abort,     // std::abort() (SIGABRT)
  Assert,    // prints a failed assertion's message (glibc's format) on stderr, then aborts
  Hang,      // ignores the termination condition and sleeps forever
  Oom,       // allocates 16 MB blocks until allocation fails (meant for the max_memory cap)
};

/// "none", "segfault", "abort", "assert", "hang", "oom".
[[nodiscard]] std::string_view faultName(Fault fault) noexcept;
/// The fault called `name` (exact lower case), or nullopt.
[[nodiscard]] std::optional<Fault> parseFault(std::string_view name) noexcept;

/// A geometric planner for tests. Parameter `fault` (none | segfault | abort | assert | hang | oom) is set
/// by name through its ParamSet (config: planner_params: {DebugFaultPlanner: {fault: abort}}); an
/// unknown value is rejected. Parameter `allocate_mb` makes solve() hold that much touched memory. Not
/// thread-safe; one solve() at a time, like any OMPL planner.
class DebugFaultPlanner final : public ompl::base::Planner {
 public:
  DebugFaultPlanner(const ompl::base::SpaceInformationPtr& si, const std::string& name, Fault fault);

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;

  void setFault(Fault fault) noexcept { fault_ = fault; }
  [[nodiscard]] Fault fault() const noexcept { return fault_; }
  void setAllocateMb(int mb) noexcept { allocateMb_ = mb < 0 ? 0 : mb; }
  [[nodiscard]] int allocateMb() const noexcept { return allocateMb_; }

 private:
  Fault fault_;
  int allocateMb_ = 0;  // parameter allocate_mb: MB held (every page touched) during solve()
};

/// Registers the debug planners with planning::registerExtraPlanner(), which also makes the config
/// accept their names: DebugFaultPlanner (fault none unless planner_params sets it) and one name
/// per fixed fault, DebugSegfault, DebugAbort, DebugAssert, DebugHang and DebugOom, so that one config can
/// run every fault. Idempotent; call it before loading a config that names them. Not thread-safe.
void registerDebugPlanners();

/// The environment variable that makes the app call registerDebugPlanners().
inline constexpr const char* kDebugPlannersEnv = "VOXBENCH_DEBUG_PLANNERS";

}  // namespace voxbench::bench
