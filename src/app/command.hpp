#pragma once
// voxbench::app: the subcommands of the `voxbench` command line. Each add*Command() registers
// one subcommand on `app`; its callback stores the process exit code in `exitCode`.
// Library code returns Results; only this layer prints messages and chooses exit codes.
#include <CLI/CLI.hpp>

namespace voxbench::app {

/// Exit codes: 0 ok, 1 runtime failure (bad input, missing file), 2 usage error (CLI11's).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;

void addInfoCommand(CLI::App& app, int& exitCode);

}  // namespace voxbench::app
