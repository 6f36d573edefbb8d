// `voxbench info MAP`: resolution, extent, leaf and occupied counts, memory.
#include <cstdio>

#include "command.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::app {

void addInfoCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("info", "Print a map's resolution, extent, leaf counts and memory");
  auto path = std::make_shared<std::string>();
  cmd->add_option("map", *path, "OctoMap file (.bt or .ot)")->required();
  cmd->callback([path, &exitCode] {
    auto map = env::loadMap(*path);
    if (!map) {
      std::fprintf(stderr, "error: %s\n", map.error().describe().c_str());
      exitCode = kExitFailure;
      return;
    }
    std::fputs(env::describe(map.value()).c_str(), stdout);
    if (const std::string w = env::staleInnerWarning(map.value()); !w.empty()) {
      std::fprintf(stderr, "warning: %s: %s\n", path->c_str(), w.c_str());
    }
    exitCode = kExitOk;
  });
}

}  // namespace voxbench::app
