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

/// A control character YAML does not allow is refused, naming its line. Then, in a forked child
/// bounded to 3 s and 512 MiB (core::runBounded), the parser's events are counted (no nodes
/// built): past more than any YAML text of this size can produce, the parser is looping, and the
/// refusal names the line it loops on; else the text is read in full there, for any other way it
/// may not finish or crash. The line is then the last one the parser reached. Fuzzing builds
/// (FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION) count in the process and skip the child.
[[nodiscard]] std::optional<YamlRefusal> refuseUnreadableYaml(std::string_view text);

}  // namespace voxbench::config
