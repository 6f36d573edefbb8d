#pragma once
// voxbench::config private helpers: reading a yaml-cpp node tree with error collection.
//
// Index:
//   Diagnostics      - collects "file:line: key.path: message" errors, never stops early.
//   Entry, MapReader - one map's entries; take() keys by name, then finish() reports unknown keys.
//   describeNode()   - how a node reads in an error ("got "-1"", "got a map", "got nothing").
//   readDouble(), readInt(), readUint64(), readString() - typed scalar readers.
//   closestKey()     - the valid key nearest to a misspelt one, if the edit distance is small.
// Not thread-safe; one Diagnostics per parse.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace voxbench::config::detail {

/// Collects errors of one config source. Lines are 1-based.
class Diagnostics {
 public:
  explicit Diagnostics(std::string source) : source_(std::move(source)) {}

  /// Records `<source>:<line>: <path>: <message>` (the path part is dropped when empty).
  void add(int line, std::string_view path, std::string_view message);
  /// Records a line that is already formatted (e.g. a parser error with a column).
  void addRaw(int line, std::string text);

  [[nodiscard]] bool empty() const noexcept { return errors_.empty(); }
  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  /// The errors sorted by line (stable), one formatted line each.
  [[nodiscard]] std::vector<std::string> lines() const;

 private:
  struct Item {
    int line;
    std::string text;
  };
  std::string source_;
  std::vector<Item> errors_;
};

/// 1-based line of a node; `fallback` when yaml-cpp has no mark for it (e.g. a null value).
[[nodiscard]] int lineOf(const YAML::Node& node, int fallback = 1);

/// One `key: value` pair of a map, with its full path and the key's 1-based line.
struct Entry {
  std::string key;
  std::string path;  // e.g. "state_space_boundries.minx"
  int line = 1;
  YAML::Node value;
};

/// The entries of one YAML map. Reports duplicate and non-scalar keys on construction.
class MapReader {
 public:
  /// `node` must be a map (or null, read as empty). `path` is the map's own path ("" at the top).
  MapReader(const YAML::Node& node, std::string path, int line, Diagnostics& diag);

  /// The entry named `key` (exact match), marking it as known; nullopt if absent.
  [[nodiscard]] std::optional<Entry> take(std::string_view key);
  /// Marks `key` as known without reading it (accepted and ignored keys).
  void ignore(std::string_view key) { (void)take(key); }
  /// Reports every entry not taken as an unknown key, suggesting the closest of `validKeys`.
  /// With `listValid`, the message also lists the valid keys when nothing is close.
  void finish(const std::vector<std::string_view>& validKeys, bool listValid);

  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] int line() const noexcept { return line_; }
  /// The path of a child key, e.g. "state_space_boundries" + "minx".
  [[nodiscard]] std::string childPath(std::string_view key) const;
  /// Every entry in file order (for maps whose keys are data, e.g. planner_params).
  [[nodiscard]] std::vector<Entry> takeAll();

 private:
  std::string path_;
  int line_;
  Diagnostics& diag_;
  std::vector<Entry> entries_;
  std::vector<bool> taken_;
};

/// "got \"-1\"", "got the string \"1.0\"", "got a map", "got a list", "got nothing".
[[nodiscard]] std::string describeNode(const YAML::Node& node);

/// Reports `<path>: expected <expected>, <describeNode(value)>` at the entry's line.
void reportExpected(Diagnostics& diag, const Entry& entry, std::string_view expected);
void reportExpected(Diagnostics& diag, int line, std::string_view path, const YAML::Node& value,
                    std::string_view expected);

/// A finite number (plain YAML scalar, not quoted) accepted by `valid`; else reports
/// `expected <expected>` and returns nullopt.
[[nodiscard]] std::optional<double> readDouble(Diagnostics& diag, const Entry& entry,
                                               const std::function<bool(double)>& valid,
                                               std::string_view expected);
/// An integer >= `minimum` (plain YAML scalar).
[[nodiscard]] std::optional<int> readInt(Diagnostics& diag, const Entry& entry, int minimum,
                                         std::string_view expected);
/// A non-negative 64-bit integer (plain YAML scalar).
[[nodiscard]] std::optional<std::uint64_t> readUint64(Diagnostics& diag, const Entry& entry,
                                                      std::string_view expected);
/// Any scalar's text (quoted or plain); empty text is rejected unless `allowEmpty`.
[[nodiscard]] std::optional<std::string> readString(Diagnostics& diag, const Entry& entry,
                                                    std::string_view expected, bool allowEmpty = false);

/// Parses a whole string as a finite double (accepts a leading '+'); nullopt otherwise.
[[nodiscard]] std::optional<double> parseDouble(std::string_view text);

/// Levenshtein distance, case-insensitive.
[[nodiscard]] std::size_t editDistance(std::string_view a, std::string_view b);
/// The candidate closest to `key` when its edit distance is small for the key's length.
[[nodiscard]] std::optional<std::string> closestKey(std::string_view key,
                                                    const std::vector<std::string_view>& candidates);

/// "a, b, c".
[[nodiscard]] std::string joinNames(const std::vector<std::string>& names);

}  // namespace voxbench::config::detail
