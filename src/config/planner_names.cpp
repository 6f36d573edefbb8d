#include "voxbench/config/planner_names.hpp"

#include <algorithm>
#include <cctype>
#include <mutex>
#include <utility>

namespace voxbench::config {
namespace {

// Lower-case, '*' -> "star", '#' -> "sharp", drop ' ', '-' and '_'.
std::string normalise(std::string_view name) {
  std::string out;
  for (char c : name) {
    if (c == '*') {
      out += "star";
    } else if (c == '#') {
      out += "sharp";
    } else if (c == ' ' || c == '-' || c == '_') {
      continue;
    } else {
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
  }
  return out;
}

const std::vector<std::pair<std::string, std::string>>& aliases() {
  // normalised alias -> canonical
  static const std::vector<std::pair<std::string, std::string>> kAliases = {
      {"rrtx", "RRTXstatic"},
      {"rrtxstar", "RRTXstatic"},
      {"fmtstar", "FMT"},
      {"cforest", "CForest"},
      {"aps", "AnytimePathShortening"},
      {"anytimepartshortening", "AnytimePathShortening"},
      {"spars2", "SPARStwo"},
      {"informedrrt", "InformedRRTstar"},
  };
  return kAliases;
}

std::vector<std::string>& extraNames() {
  static std::vector<std::string> names;
  return names;
}
std::mutex& extraMutex() {
  static std::mutex m;
  return m;
}

}  // namespace

const std::vector<std::string>& plannerNames() {
  static const std::vector<std::string> kNames = {"PRMstar",    "LazyPRMstar",
                                                  "RRTstar",    "RRTsharp",
                                                  "RRTXstatic", "InformedRRTstar",
                                                  "BITstar",    "ABITstar",
                                                  "AITstar",    "LBTRRT",
                                                  "SST",        "SPARS",
                                                  "SPARStwo",   "FMT",
                                                  "CForest",    "AnytimePathShortening"};
  return kNames;
}

std::optional<std::string> canonicalPlannerName(std::string_view name) {
  const std::string key = normalise(name);
  if (key.empty()) return std::nullopt;
  for (const auto& canonical : plannerNames()) {
    if (normalise(canonical) == key) return canonical;
  }
  for (const auto& [alias, canonical] : aliases()) {
    if (alias == key) return canonical;
  }
  std::lock_guard lock(extraMutex());
  for (const auto& extra : extraNames()) {
    if (normalise(extra) == key) return extra;
  }
  return std::nullopt;
}

void registerExtraPlannerName(const std::string& name) {
  std::lock_guard lock(extraMutex());
  if (std::find(extraNames().begin(), extraNames().end(), name) == extraNames().end()) {
    extraNames().push_back(name);
  }
}

}  // namespace voxbench::config
