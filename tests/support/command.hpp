#pragma once
// Runs a command line through the shell for the command-line tests: its exit code (128 + the
// signal when killed) and its stdout and stderr together.
//
// Index:
//   Outcome        - exit code and output.
//   startCommand() - starts `command 2>&1` and returns its pipe (null when it cannot start).
//   finishCommand()- reads the pipe to its end and closes it.
//   runCommand()   - both.
//   slurp()        - a whole file as bytes ("" when it cannot be read).
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace voxbench::testing {

struct Outcome {
  int code = -1;
  std::string output;  // stdout and stderr
};

inline FILE* startCommand(const std::string& command) {
  return ::popen((command + " 2>&1").c_str(), "r");
}

inline Outcome finishCommand(FILE* pipe) {
  Outcome o;
  if (!pipe) return o;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) o.output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return o;
}

inline Outcome runCommand(const std::string& command) {
  return finishCommand(startCommand(command));
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace voxbench::testing
