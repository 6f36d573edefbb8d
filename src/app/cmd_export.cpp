// `voxbench export DB --ompl-log FILE | --csv FILE | --sqlite FILE`.
#include <cstdio>
#include <filesystem>

#include "command.hpp"
#include "voxbench/bench/export.hpp"
#include "voxbench/bench/store.hpp"

namespace voxbench::app {

void addExportCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string db, log, csv, sqlite;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("export", "Export a results database to OMPL's .log format or CSV");
  cmd->add_option("db", args->db, "Results database")->required();
  cmd->add_option("--ompl-log", args->log, "OMPL benchmark log to write (one per state space)");
  cmd->add_option("--csv", args->csv, "CSV file to write, one row per run");
  cmd->add_option(
      "--sqlite", args->sqlite,
      "A self-contained copy of the database to write (one file, no -wal: opens read-only anywhere)");
  cmd->callback([args, &exitCode] {
    if (args->log.empty() && args->csv.empty() && args->sqlite.empty()) {
      printError("export: give --ompl-log FILE, --csv FILE and/or --sqlite FILE");
      exitCode = kExitFailure;
      return;
    }
    for (const std::string* out : {&args->log, &args->csv, &args->sqlite}) {
      std::error_code ec;
      if (!out->empty() && std::filesystem::is_directory(*out, ec)) {
        printError(*out + ": is a directory; give the file to write");
        exitCode = kExitFailure;
        return;
      }
    }
    auto store = bench::ResultStore::openReadOnly(args->db);
    if (!store) {
      printError(store.error().describe());
      exitCode = kExitFailure;
      return;
    }
    if (!args->log.empty()) {
      auto files = bench::exportOmplLog(store.value(), args->log);
      if (!files) {
        printError(files.error().describe());
        exitCode = kExitFailure;
        return;
      }
      for (const auto& f : files.value()) std::printf("wrote %s\n", f.c_str());
    }
    if (!args->csv.empty()) {
      if (auto s = bench::exportCsv(store.value(), args->csv); !s) {
        printError(s.error().describe());
        exitCode = kExitFailure;
        return;
      }
      std::printf("wrote %s\n", args->csv.c_str());
    }
    if (!args->sqlite.empty()) {
      if (auto s = store->snapshotTo(args->sqlite); !s) {
        printError(s.error().describe());
        exitCode = kExitFailure;
        return;
      }
      std::printf("wrote %s\n", args->sqlite.c_str());
    }
    exitCode = kExitOk;
  });
}

}  // namespace voxbench::app
