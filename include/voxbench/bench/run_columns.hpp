#pragma once
// voxbench::bench run columns: the per-run properties, defined once for the results database's
// `runs` table and OMPL's .log export. OMPL names properties with spaces ("solution length");
// its log parser and Planner Arena turn spaces into underscores for the column names.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "voxbench/bench/records.hpp"

namespace voxbench::bench {

struct RunColumn {
  std::string omplName;  // "solution length"
  std::string type;      // "REAL", "INTEGER", "BOOLEAN", "ENUM"
  /// The value for a run; nullopt where it does not apply (NaN, not reported).
  std::function<std::optional<double>(const RunRecord&)> value;
  /// Writes a stored value back into a run (nullopt: NaN or "not reported").
  std::function<void(RunRecord&, std::optional<double>)> set;

  /// The SQL column name ("solution_length").
  [[nodiscard]] std::string column() const;
};

/// All property columns, in the order of the database and the log.
[[nodiscard]] const std::vector<RunColumn>& runColumns();

}  // namespace voxbench::bench
