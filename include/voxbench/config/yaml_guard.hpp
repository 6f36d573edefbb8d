#pragma once
// voxbench::config::refuseUnreadableYaml: whether yaml-cpp 0.7 (Debian 12) can be trusted to read a
// text. On some malformed text it never returns: it loops, producing values without reading further
// (found by tests/fuzz). The config reader and the scene-script reader call this first and refuse
// what it refuses, with the line where it can name one.
#include <optional>
#include <string>
#include <string_view>

namespace voxbench::config {

struct YamlRefusal {
  int line = 0;  // 1-based; 0 when no line can be named
  std::string message;
};

/// In order: a control character YAML does not allow; a ',' where yaml-cpp loops on it; more
/// parser events than any YAML text of this size can produce (a loop, stopped in the process at
/// the line it loops on); and, outside fuzzing builds, a read in a forked child bounded to 3 s and
/// 512 MiB (core::runBounded) for any other way it may not finish or crash.
[[nodiscard]] std::optional<YamlRefusal> refuseUnreadableYaml(std::string_view text);

}  // namespace voxbench::config
