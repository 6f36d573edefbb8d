#pragma once
// voxbench::config planner names: the 16 optimizing planners of the paper's Table I, by OMPL
// name, and the aliases users write (the paper's names: "RRT*", "PRM*", "APS", ...).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace voxbench::config {

/// The canonical OMPL names, in the paper's Table I order.
[[nodiscard]] const std::vector<std::string>& plannerNames();

/// Maps an OMPL name or alias (case-insensitive, '*' = "star", '#' = "sharp") to the
/// canonical name; nullopt when unknown. Names registered with registerExtraPlannerName()
/// (test-only planners) are accepted too.
[[nodiscard]] std::optional<std::string> canonicalPlannerName(std::string_view name);

/// Lets a test build accept an extra planner name (e.g. the crash-test planner).
void registerExtraPlannerName(const std::string& name);

}  // namespace voxbench::config
