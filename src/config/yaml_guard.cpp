#include "voxbench/config/yaml_guard.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <utility>

#include "voxbench/core/bounded.hpp"

namespace voxbench::config {
namespace {

// The line (1-based) of a ',' that starts a token outside any [list] or {map}, or 0. yaml-cpp
// 0.7 loops on such text (",", " ,", "- a\n,"; after a node's tag or anchor: "!,", "&a ,"; after
// a quoted scalar or a flow collection: "\"\",", "[a],"); refusing it here names its line.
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
// skips a NUL and then loops on what follows it ("\0,").
std::pair<int, unsigned char> controlCharacter(std::string_view text) {
  int line = 1;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') ++line;
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) return {line, c};
  }
  return {0, 0};
}

// Counts the parser's events and stops it past `limit`. A YAML text yields at most a few events
// per byte (":" alone, the densest, yields 6 for 1 byte: document, map, two nulls, their ends), so
// more than 4 per byte plus 16 means the parser produces values without reading: yaml-cpp 0.7's
// endless loops do exactly that.
class EventBudget : public YAML::EventHandler {
 public:
  struct Exceeded {
    YAML::Mark mark;
  };
  explicit EventBudget(std::size_t limit) : limit_(limit) {}

  void OnDocumentStart(const YAML::Mark& m) override { tick(m); }
  void OnDocumentEnd() override { tick(last_); }
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { tick(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { tick(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override {
    tick(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    tick(m);
  }
  void OnSequenceEnd() override { tick(last_); }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    tick(m);
  }
  void OnMapEnd() override { tick(last_); }

 private:
  void tick(const YAML::Mark& m) {
    last_ = m;
    if (++count_ > limit_) throw Exceeded{m};
  }
  std::size_t limit_;
  std::size_t count_ = 0;
  YAML::Mark last_ = YAML::Mark::null_mark();
};

}  // namespace

std::optional<YamlRefusal> refuseUnreadableYaml(std::string_view text) {
  if (const auto [line, c] = controlCharacter(text); line > 0) {
    char what[96];
    std::snprintf(what, sizeof what, "control character 0x%02x (YAML allows none but tab and line ends)", c);
    return YamlRefusal{line, what};
  }
  if (const int line = strayComma(text); line > 0)
    return YamlRefusal{line, "a ',' outside a [list] or {map}"};
  const std::string copy(text);
  try {
    std::istringstream in(copy);
    YAML::Parser parser(in);
    EventBudget budget(4 * copy.size() + 16);
    while (parser.HandleNextDocument(budget)) {
    }
  } catch (const EventBudget::Exceeded& e) {
    return YamlRefusal{e.mark.is_null() ? 0 : e.mark.line + 1,
                       "the YAML reader (yaml-cpp 0.7) loops here without reading further; check the "
                       "quoting, tags ('!'), anchors ('&') and the [lists] and {maps} on this line"};
  } catch (...) {
    // A syntax error: the caller's own read reports it with its line.
  }
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
  // The fuzz targets run the rest in the process: a loop the budget misses is a finding there.
  switch (core::runBounded([&copy] { (void)YAML::LoadAll(copy); })) {
    case core::BoundedEnd::Finished:
      break;
    case core::BoundedEnd::TimedOut:
      return YamlRefusal{0,
                         "the YAML reader (yaml-cpp 0.7) did not finish within 3 s; check the quoting, "
                         "tags ('!'), anchors ('&') and the [lists] and {maps}"};
    case core::BoundedEnd::OutOfMemory:
      return YamlRefusal{0, "the YAML reader (yaml-cpp 0.7) ran out of memory (512 MiB) on this text"};
    case core::BoundedEnd::Crashed:
      return YamlRefusal{0, "the YAML reader (yaml-cpp 0.7) crashed on this text"};
  }
#endif
  return std::nullopt;
}

}  // namespace voxbench::config
