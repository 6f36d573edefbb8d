#include "yaml_reader.hpp"

#include <algorithm>
#include <cassert>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

namespace voxbench::config::detail {
namespace {

// True for scalars that YAML types as strings regardless of content: quoted ("1.0", '1.0')
// or explicitly tagged !!str. Such a scalar is not accepted where a number is expected.
bool isStringTyped(const YAML::Node& node) {
  const std::string& tag = node.Tag();
  return tag == "!" || tag == "tag:yaml.org,2002:str";
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

template <typename Int>
std::optional<Int> parseInteger(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  Int value{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc{} || ptr != end || text.empty()) return std::nullopt;
  return value;
}

}  // namespace

void Diagnostics::add(int line, std::string_view path, std::string_view message) {
  std::string text = source_ + ":" + std::to_string(line) + ": ";
  if (!path.empty()) {
    text += path;
    text += ": ";
  }
  text += message;
  errors_.push_back({line, std::move(text)});
}

void Diagnostics::addRaw(int line, std::string text) {
  errors_.push_back({line, std::move(text)});
}

std::vector<std::string> Diagnostics::lines() const {
  std::vector<Item> sorted = errors_;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const Item& a, const Item& b) { return a.line < b.line; });
  std::vector<std::string> out;
  out.reserve(sorted.size());
  for (auto& item : sorted) out.push_back(std::move(item.text));
  return out;
}

int lineOf(const YAML::Node& node, int fallback) {
  if (!node.IsDefined()) return fallback;
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : fallback;
}

MapReader::MapReader(const YAML::Node& node, std::string path, int line, Diagnostics& diag)
    : path_(std::move(path)), line_(line), diag_(diag) {
  assert(node.IsMap() || node.IsNull());
  if (!node.IsMap()) return;
  for (auto it = node.begin(); it != node.end(); ++it) {
    // it-> yields a temporary pair: copy the (cheap, shared) nodes out of it.
    const YAML::Node keyNode = it->first;
    const YAML::Node valueNode = it->second;
    const int keyLine = lineOf(keyNode, line_);
    if (!keyNode.IsScalar()) {
      diag_.add(
          keyLine, path_,
          "expected a plain key name, got a " + std::string(keyNode.IsMap() ? "map" : "list") + " as a key");
      continue;
    }
    const std::string key = keyNode.Scalar();
    const auto dup =
        std::find_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.key == key; });
    if (dup != entries_.end()) {
      diag_.add(keyLine, childPath(key),
                "duplicate key (first given at line " + std::to_string(dup->line) + ")");
      continue;
    }
    entries_.push_back({key, childPath(key), keyLine, valueNode});
    taken_.push_back(false);
  }
}

std::optional<Entry> MapReader::take(std::string_view key) {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].key == key) {
      taken_[i] = true;
      return entries_[i];
    }
  }
  return std::nullopt;
}

std::vector<Entry> MapReader::takeAll() {
  std::fill(taken_.begin(), taken_.end(), true);
  return entries_;
}

void MapReader::finish(const std::vector<std::string_view>& validKeys, bool listValid) {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (taken_[i]) continue;
    const Entry& e = entries_[i];
    std::string message = "unknown key";
    if (auto suggestion = closestKey(e.key, validKeys)) {
      message += "; did you mean " + *suggestion + "?";
    } else if (listValid) {
      std::vector<std::string> names(validKeys.begin(), validKeys.end());
      message += "; valid keys: " + joinNames(names);
    } else {
      message += " (see the configuration reference in README.md)";
    }
    diag_.add(e.line, e.path, message);
  }
}

std::string MapReader::childPath(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string describeNode(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "got nothing";
  if (node.IsMap()) return "got a map";
  if (node.IsSequence()) return "got a list";
  if (isStringTyped(node)) return "got the string \"" + node.Scalar() + "\"";
  return "got \"" + node.Scalar() + "\"";
}

void reportExpected(Diagnostics& diag, int line, std::string_view path, const YAML::Node& value,
                    std::string_view expected) {
  diag.add(line, path, "expected " + std::string(expected) + ", " + describeNode(value));
}

void reportExpected(Diagnostics& diag, const Entry& entry, std::string_view expected) {
  reportExpected(diag, entry.line, entry.path, entry.value, expected);
}

std::optional<double> parseDouble(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value, std::chars_format::general);
  if (ec != std::errc{} || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<double> readDouble(Diagnostics& diag, const Entry& entry,
                                 const std::function<bool(double)>& valid, std::string_view expected) {
  if (entry.value.IsScalar() && !isStringTyped(entry.value)) {
    if (auto v = parseDouble(entry.value.Scalar()); v && valid(*v)) return v;
  }
  reportExpected(diag, entry, expected);
  return std::nullopt;
}

std::optional<int> readInt(Diagnostics& diag, const Entry& entry, int minimum, std::string_view expected) {
  if (entry.value.IsScalar() && !isStringTyped(entry.value)) {
    if (auto v = parseInteger<int>(entry.value.Scalar()); v && *v >= minimum) return v;
  }
  reportExpected(diag, entry, expected);
  return std::nullopt;
}

std::optional<std::uint64_t> readUint64(Diagnostics& diag, const Entry& entry, std::string_view expected) {
  if (entry.value.IsScalar() && !isStringTyped(entry.value)) {
    if (auto v = parseInteger<std::uint64_t>(entry.value.Scalar())) return v;
  }
  reportExpected(diag, entry, expected);
  return std::nullopt;
}

std::optional<std::string> readString(Diagnostics& diag, const Entry& entry, std::string_view expected,
                                      bool allowEmpty) {
  if (entry.value.IsScalar() && (allowEmpty || !entry.value.Scalar().empty())) {
    return entry.value.Scalar();
  }
  reportExpected(diag, entry, expected);
  return std::nullopt;
}

namespace {

// The edit distance, or `limit + 1` as soon as a whole row of the table exceeds `limit` (every
// later row is at least as large). x and y are lower case.
std::size_t boundedEditDistance(std::string_view x, std::string_view y, std::size_t limit) {
  std::vector<std::size_t> row(y.size() + 1);
  for (std::size_t j = 0; j <= y.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= x.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    std::size_t rowMin = row[0];
    for (std::size_t j = 1; j <= y.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (x[i - 1] == y[j - 1] ? 0 : 1)});
      diagonal = above;
      rowMin = std::min(rowMin, row[j]);
    }
    if (rowMin > limit) return limit + 1;
  }
  return row[y.size()];
}

}  // namespace

std::size_t editDistance(std::string_view a, std::string_view b) {
  const std::string x = lower(a), y = lower(b);
  return boundedEditDistance(x, y, std::numeric_limits<std::size_t>::max() - 1);
}

std::optional<std::string> closestKey(std::string_view key, const std::vector<std::string_view>& candidates) {
  // Small means at most a third of the key's length, between 1 and 3 edits.
  const std::size_t limit = std::clamp<std::size_t>(key.size() / 3, 1, 3);
  std::optional<std::string> best;
  std::size_t bestDistance = std::numeric_limits<std::size_t>::max();
  const std::string lowerKey = lower(key);
  for (const auto candidate : candidates) {
    // The distance is at least the difference in length: skip the candidates it rules out.
    const std::size_t gap =
        key.size() > candidate.size() ? key.size() - candidate.size() : candidate.size() - key.size();
    if (gap > limit) continue;
    const std::size_t d = boundedEditDistance(lowerKey, lower(candidate), limit);
    if (d <= limit && d < bestDistance) {
      best = std::string(candidate);
      bestDistance = d;
    }
  }
  return best;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

}  // namespace voxbench::config::detail
