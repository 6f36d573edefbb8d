#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <ompl/config.h>

#include "experiment_internal.hpp"

namespace voxbench::bench {
using core::Error;
using core::Result;
using core::Status;

// Debian's ompl/config.h defines OMPL_VERSION as "", so build it from its parts.
std::string omplVersion() {
  return std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
         std::to_string(OMPL_PATCH_VERSION);
}

std::string hostName() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string cpuInfo() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model;
  int cores = 0;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      ++cores;
      if (model.empty()) model = line.substr(line.find(':') + 2);
    }
  }
  return model + " (" + std::to_string(cores) + " logical cores)";
}

std::string nowIso() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", std::gmtime(&t));
  return buf;
}

namespace {

struct Fingerprint {
  std::string hash;  // 16 hex digits
  std::uintmax_t size = 0;
};

// FNV-1a (64-bit) of the file's bytes, and its size: what identifies a map's content.
Result<Fingerprint> fileFingerprint(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path.string() + ": cannot read the map to fingerprint it"};
  std::uint64_t h = 0xcbf29ce484222325ull;
  std::uintmax_t size = 0;
  std::vector<char> buf(1 << 20);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(buf[i])) * 0x100000001b3ull;
    size += n;
  }
  if (in.bad()) return Error{path.string() + ": read error while fingerprinting the map"};
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return Fingerprint{hex, size};
}

// The experiment's meaning: every setting, without the names of the files that led to it (the
// config's own name, the output path, the map's path: the map counts by its content).
std::string meaningYaml(const config::BenchmarkConfig& config) {
  config::BenchmarkConfig c = config;
  c.sourceFile.clear();
  c.resultsOutputFile.clear();
  c.octomapFile.clear();
  for (auto& [planner, params] : c.plannerParams) {
    for (auto& p : params) p.line = 0;
  }
  for (auto* params : {&c.solvability.params, &c.groundTruth.params}) {
    for (auto& p : *params) p.line = 0;
  }
  return config::toYaml(c);
}

// The top-level keys whose YAML differs between two toYaml() texts, with both values when short.
std::string describeYamlDifference(const std::string& was, const std::string& now) {
  auto blocks = [](const std::string& text) {
    std::map<std::string, std::string> out;
    std::istringstream in(text);
    std::string line, key;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      if (line[0] != ' ' && line[0] != '-') {
        key = line.substr(0, line.find(':'));
        out[key] = line.substr(std::min(line.size(), key.size() + 1));
      } else {
        out[key] += "\n" + line;
      }
    }
    return out;
  };
  const auto a = blocks(was), b = blocks(now);
  std::string out;
  auto trim = [](std::string v) {
    while (!v.empty() && v.front() == ' ') v.erase(0, 1);
    return v.find('\n') == std::string::npos && v.size() <= 40 ? v : std::string("...");
  };
  for (const auto& [key, value] : b) {
    auto it = a.find(key);
    if (it != a.end() && it->second == value) continue;
    out += (out.empty() ? "" : ", ") + key + ": " +
           (it == a.end() ? std::string("(absent)") : trim(it->second)) + " in the database, " + trim(value) +
           " now";
  }
  for (const auto& [key, value] : a) {
    if (!b.count(key)) out += (out.empty() ? "" : ", ") + key + ": absent now";
  }
  return out.empty() ? "its settings differ" : out;
}

// "" when the stored identity matches `identity`; otherwise what differs, for the user.
Result<std::string> identityDifference(ResultStore& store, const env::Map& map, const std::string& resolved,
                                       const std::vector<std::pair<std::string, std::string>>& identity) {
  std::vector<std::string> differences;
  for (const auto& [key, now] : identity) {
    auto was = store.meta(key);
    if (!was) return was.error();
    if (!was.value()) {
      // A database from before this key existed: its config_yaml is all there is to compare.
      if (key != "experiment") continue;
      auto yaml = store.meta("config_yaml");
      if (!yaml) return yaml.error();
      if (yaml.value() && *yaml.value() != resolved) differences.push_back("its configuration differs");
      continue;
    }
    if (*was.value() == now) continue;
    if (key == "experiment") {
      differences.push_back(describeYamlDifference(*was.value(), now));
    } else if (key == "map_hash") {
      auto size = store.meta("map_size");
      differences.push_back("the map " + map.source().string() +
                            ": content changed since this database was started (hash " + *was.value() + ", " +
                            (size && size.value() ? *size.value() : std::string("?")) + " bytes; now hash " +
                            now + ")");
    } else if (key == "collision_checker") {
      differences.push_back("collision_checker: " + *was.value() + " in the database, " + now + " now");
    }
  }
  std::string out;
  for (const auto& d : differences) out += (out.empty() ? "" : "; ") + d;
  return out;
}

}  // namespace

// Reproducibility: the resolved config goes with the results, and a database continues only the
// experiment it was started with: the same meaning (settings, map content, checker), whatever the
// spelling of the paths that led to it.
Status checkAndRecordMeta(ResultStore& store, const config::BenchmarkConfig& config, const env::Map& map,
                          const collision::CollisionChecker& checker, const ExperimentOptions& options,
                          const std::string& resolved) {
  auto fingerprint = fileFingerprint(map.source());
  if (!fingerprint) return fingerprint.error();
  const std::vector<std::pair<std::string, std::string>> identity = {
      {"experiment", meaningYaml(config)},
      {"map_hash", fingerprint->hash},
      {"map_size", std::to_string(fingerprint->size)},
      {"collision_checker", std::string(checker.name())}};
  auto stored = store.meta("config_yaml");
  if (!stored) return stored.error();
  auto runs = store.runCount();
  if (!runs) return runs.error();
  if (stored.value()) {
    auto difference = identityDifference(store, map, resolved, identity);
    if (!difference) return difference.error();
    if (!difference->empty()) {
      if (runs.value() > 0) {
        return Error{store.path().string() + ": this database holds another experiment (" + *difference +
                     "); run it with the config it was started with (vb_meta.config_yaml), write to a new "
                     "--out, or --force to delete its " +
                     std::to_string(runs.value()) + " runs and start over"};
      }
      // No run is stored: nothing is lost by starting the corrected experiment here.
      if (auto s = store.clearExperiment(); !s) return s.error();
      stored.value().reset();
    }
  }
  const std::string shard = options.shard.count > 0 ? std::to_string(options.shard.index) + "/" +
                                                          std::to_string(options.shard.count)
                                                    : std::string("all");
  auto storedShard = store.meta("shard");
  if (!storedShard) return storedShard.error();
  if (storedShard.value() && *storedShard.value() != shard) {
    return Error{store.path().string() + ": this database holds shard " + *storedShard.value() + "; shard " +
                 shard + " must go to its own --out (one database per shard)"};
  }
  if (!storedShard.value()) {
    if (auto s = store.setMeta("shard", shard); !s) return s.error();
    // What merge joins: problem parts (--problems-only) or trial parts.
    if (auto s = store.setMeta("role", options.problemsOnly ? "problems" : "trials"); !s) return s.error();
  }
  if (!options.resume && runs.value() > 0) {
    return Error{store.path().string() + ": the database already holds " + std::to_string(runs.value()) +
                 " runs; pass --resume to continue it, --force to start over, or choose another --out"};
  }
  if (stored.value()) return {};
  std::vector<std::pair<std::string, std::string>> meta = {
      {"config_yaml", resolved},
      {"voxbench_version", VOXBENCH_VERSION},
      {"ompl_version", omplVersion()},
      {"hostname", hostName()},
      {"cpuinfo", cpuInfo()},
      {"started", nowIso()},
      {"map", map.source().string()},
      {"map_repair", map.stats().innerRepaired ? "update_inner_occupancy" : "none"},
      {"isolation", config.isolation == config::Isolation::Process ? "process" : "none"}};
  meta.insert(meta.end(), identity.begin(), identity.end());
  for (const auto& [k, v] : meta) {
    if (auto s = store.setMeta(k, v); !s) return s.error();
  }
  return {};
}

}  // namespace voxbench::bench
