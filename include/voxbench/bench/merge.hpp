#pragma once
// voxbench::bench merge: the shards of one benchmark (`run --problems P --shard K/N`) joined into
// one results database, as if one run had made it: the same problem set and run keys, every run
// with its progress and path, a self-contained file (no WAL) that Planner Arena opens. The shards
// of problem making (`run --problems-only --shard K/N`) merge the same way into one problems database.
#include <filesystem>
#include <string>
#include <vector>

#include "voxbench/core/error.hpp"

namespace voxbench::bench {

struct MergeOptions {
  bool allowPartial = false;  // write the database even when runs are missing
};

struct MergeReport {
  int parts = 0;
  int runs = 0;                      // runs in the merged database
  int expected = 0;                  // runs of the benchmark's config
  std::vector<std::string> missing;  // one line per shard with runs missing, naming some of them
};

/// Merges `parts` into a new database `out` (which must not exist). Refuses parts of another
/// benchmark (config or problem set) and two parts that hold one shard or one run. Missing runs
/// are an error naming each incomplete shard, unless options.allowPartial; `out` is then not kept.
[[nodiscard]] core::Result<MergeReport> mergeDatabases(const std::vector<std::filesystem::path>& parts,
                                                       const std::filesystem::path& out,
                                                       const MergeOptions& options = {});

}  // namespace voxbench::bench
