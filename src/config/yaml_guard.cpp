#include "yaml_guard.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>

#include "voxbench/core/bounded.hpp"

namespace voxbench::config::detail {

// The line (1-based) of a ',' that starts a token outside any [list] or {map}, or 0. yaml-cpp
// 0.7 loops allocating memory on such text (found by tests/fuzz: ",", " ,", "- a\n,"; after a
// node's tag or anchor: "!,", "&a ,"; after a quoted scalar or a flow collection: "\"\",",
// "[a],"), so it is refused before yaml-cpp reads it.
int strayComma(std::string_view text) {
  int line = 1, depth = 0;
  char quote = 0;
  bool comment = false, tokenStart = true;  // at a line's start, or after '-', '?' or ':' and spaces
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      comment = false;
      tokenStart = true;
      if (quote == '\'') quote = 0;  // a broken single-quoted scalar: yaml-cpp reports it
      continue;
    }
    if (comment) continue;
    if (quote != 0) {
      if (c == quote && (quote == '\'' || i == 0 || text[i - 1] != '\\')) {
        quote = 0;
        tokenStart = depth == 0;  // a ',' right after a quoted scalar loops too ("\"\",")
      }
      continue;
    }
    if (c == '#' && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\t' || text[i - 1] == '\n')) {
      comment = true;
    } else if (c == '"' || c == '\'') {
      quote = c;
      tokenStart = false;
    } else if (c == '[' || c == '{') {
      ++depth;
      tokenStart = false;
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
      tokenStart = depth == 0;  // and after a flow collection ("[a],")
    } else if (c == ',' && depth == 0 && tokenStart) {
      return line;
    } else if ((c == '!' || c == '&') && tokenStart) {
      // A tag or an anchor: the node's content, which starts a token, follows it.
      while (i + 1 < text.size() && std::string_view(" \t\r\n,").find(text[i + 1]) == std::string_view::npos)
        ++i;
    } else if (c == '-' || c == '?' || c == ':') {
      tokenStart = true;
    } else if (c != ' ' && c != '\t' && c != '\r') {
      tokenStart = false;
    }
  }
  return 0;
}

// The line (1-based) and byte of the first control character that YAML does not allow in a
// stream (C0 other than tab, line feed and carriage return, and DEL), or {0, 0}. yaml-cpp 0.7
// skips a NUL and then loops on what follows it (found by tests/fuzz: "\0,").
std::pair<int, unsigned char> controlCharacter(std::string_view text) {
  int line = 1;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') ++line;
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) return {line, c};
  }
  return {0, 0};
}

void checkYamlText(std::string_view text) {
  if (const auto [line, c] = controlCharacter(text); line > 0) {
    YAML::Mark mark;
    mark.line = line - 1;
    char what[64];
    std::snprintf(what, sizeof what, "control character 0x%02x (YAML allows none but tab and line ends)", c);
    throw YAML::ParserException(mark, what);
  }
  if (const int line = strayComma(text); line > 0) {
    YAML::Mark mark;
    mark.line = line - 1;
    throw YAML::ParserException(mark, "a ',' outside a [list] or {map}");
  }
}

std::string_view unfinishedYamlParse(const std::string& text) {
  const core::BoundedEnd end = core::runBounded([&text] { (void)YAML::LoadAll(text); });
  switch (end) {
    case core::BoundedEnd::TimedOut:
      return "the YAML reader (yaml-cpp 0.7) did not finish within 3 s: it loops on some malformed "
             "text, such as a ',' or a tag ('!') where no value may follow; check the quoting and "
             "the [lists] and {maps}";
    case core::BoundedEnd::OutOfMemory:
      return "the YAML reader (yaml-cpp 0.7) ran out of memory (512 MiB) on this text";
    case core::BoundedEnd::Crashed:
      return "the YAML reader (yaml-cpp 0.7) crashed on this text";
    case core::BoundedEnd::Finished:
      break;
  }
  return "";
}

}  // namespace voxbench::config::detail
