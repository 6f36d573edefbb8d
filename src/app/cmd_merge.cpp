// `voxbench merge PART... --out DB [--allow-partial]`: the shards of one benchmark in one database.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "voxbench/bench/merge.hpp"

namespace voxbench::app {
namespace {

struct MergeArgs {
  std::vector<std::string> parts;
  std::string out;
  bool allowPartial = false;
};

int runMerge(const MergeArgs& a) {
  std::vector<std::filesystem::path> parts(a.parts.begin(), a.parts.end());
  auto report = bench::mergeDatabases(parts, a.out, {.allowPartial = a.allowPartial});
  if (!report) {
    printError(report.error().describe());
    return kExitFailure;
  }
  for (const std::string& line : report->missing) std::fprintf(stderr, "warning: %s\n", line.c_str());
  std::printf("merged %d part(s): %d of %d runs into %s\n", report->parts, report->runs, report->expected,
              a.out.c_str());
  return kExitOk;
}

}  // namespace

void addMergeCommand(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<MergeArgs>();
  auto* cmd =
      app.add_subcommand("merge", "Join the shard databases of one benchmark into one results database");
  cmd->add_option("parts", args->parts, "The parts (`run --problems P --shard K/N --out part-K.db`)")
      ->required();
  cmd->add_option("--out,-o", args->out, "The merged database (must not exist)")->required();
  cmd->add_flag("--allow-partial", args->allowPartial,
                "Write the database even when some shards' runs are missing");
  cmd->callback([args, &exitCode] { exitCode = runMerge(*args); });
}

}  // namespace voxbench::app
