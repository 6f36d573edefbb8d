#pragma once
// voxbench::config private: the guards in front of yaml-cpp 0.7, which loops, runs out of memory
// or crashes on some malformed text (found by tests/fuzz).
//
// Index:
//   strayComma(), controlCharacter() - pre-checks for the known triggers, with their lines.
//   checkYamlText()                  - throws YAML::ParserException where a pre-check refuses.
//   unfinishedYamlParse()            - yaml-cpp run once in a bounded child: why it did not finish.
#include <string>
#include <string_view>
#include <utility>

namespace voxbench::config::detail {

/// The line (1-based) of a ',' that starts a token outside any [list] or {map}, or 0.
[[nodiscard]] int strayComma(std::string_view text);
/// The line (1-based) and byte of the first control character that YAML does not allow in a
/// stream (C0 other than tab, line feed and carriage return, and DEL), or {0, 0}.
[[nodiscard]] std::pair<int, unsigned char> controlCharacter(std::string_view text);
/// Throws YAML::ParserException, marked at its line, for text a pre-check refuses.
void checkYamlText(std::string_view text);
/// Parses `text` with yaml-cpp in a child bounded to 3 s and 512 MiB (core::runBounded): empty
/// when it finished (returned or threw), otherwise why not, for a "malformed YAML: " error.
[[nodiscard]] std::string_view unfinishedYamlParse(const std::string& text);

}  // namespace voxbench::config::detail
