#include "voxbench/config/yaml_guard.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <sys/mman.h>

#include <atomic>
#include <cstdio>
#include <new>
#include <sstream>
#include <string>
#include <utility>

#include "voxbench/core/bounded.hpp"

namespace voxbench::config {
namespace {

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
// What a scan left behind, in memory the forked child shares with the caller: the line of the
// parser's last event (1-based; 0 before the first) and whether the budget stopped it.
struct ScanTrace {
  std::atomic<int> line{0};
  std::atomic<bool> looped{false};
};

class EventBudget : public YAML::EventHandler {
 public:
  struct Exceeded {};
  EventBudget(std::size_t limit, ScanTrace& trace) : limit_(limit), trace_(trace) {}

  void OnDocumentStart(const YAML::Mark& m) override { tick(m); }
  void OnDocumentEnd() override { tick(); }
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { tick(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { tick(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override {
    tick(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    tick(m);
  }
  void OnSequenceEnd() override { tick(); }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    tick(m);
  }
  void OnMapEnd() override { tick(); }

 private:
  void tick(const YAML::Mark& m) {
    if (!m.is_null()) trace_.line.store(m.line + 1, std::memory_order_relaxed);
    tick();
  }
  void tick() {
    if (++count_ > limit_) throw Exceeded{};
  }
  std::size_t limit_;
  std::size_t count_ = 0;
  ScanTrace& trace_;
};

// Counts the parser's events over `text` (no nodes built) and stops it past the budget: a YAML
// text yields at most a few events per byte (":" alone yields 6 for 1 byte: document, map, two
// nulls, their ends; "[:]" repeated, the densest found, 2.7), so more than 4 per byte plus 16
// means the parser produces values without reading, as yaml-cpp 0.7's endless loops do.
void scan(const std::string& text, ScanTrace& trace) {
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    EventBudget budget(4 * text.size() + 16, trace);
    while (parser.HandleNextDocument(budget)) {
    }
  } catch (const EventBudget::Exceeded&) {
    trace.looped.store(true);
  } catch (...) {
    // A syntax error: the caller's own read reports it with its line.
  }
}

}  // namespace

std::optional<YamlRefusal> refuseUnreadableYaml(std::string_view text) {
  if (const auto [line, c] = controlCharacter(text); line > 0) {
    char what[96];
    std::snprintf(what, sizeof what, "control character 0x%02x (YAML allows none but tab and line ends)", c);
    return YamlRefusal{line, what};
  }
  const std::string copy(text);
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
  // The fuzz targets scan in the process: a loop the budget misses is a finding there.
  ScanTrace local;
  ScanTrace* trace = &local;
  scan(copy, *trace);
  const core::BoundedEnd end = core::BoundedEnd::Finished;
#else
  // The scan and a full read run in a forked child bounded in time and memory, for any way of not
  // finishing that the budget misses; the trace lives in memory both share.
  void* shared =
      ::mmap(nullptr, sizeof(ScanTrace), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (shared == MAP_FAILED) shared = nullptr;
  ScanTrace local;
  ScanTrace* trace = shared ? new (shared) ScanTrace : &local;
  const core::BoundedEnd end = core::runBounded([&copy, trace] {
    scan(copy, *trace);
    if (!trace->looped.load()) (void)YAML::LoadAll(copy);
  });
#endif
  const int line = trace->line.load();
  const bool looped = trace->looped.load();
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
  if (shared) ::munmap(shared, sizeof(ScanTrace));
#endif
  if (looped) {
    return YamlRefusal{line,
                       "the YAML reader (yaml-cpp 0.7) loops here without reading further; check the "
                       "quoting, tags ('!'), anchors ('&'), commas and the [lists] and {maps} on this "
                       "line"};
  }
  switch (end) {
    case core::BoundedEnd::Finished:
      break;
    case core::BoundedEnd::TimedOut:
      return YamlRefusal{line,
                         "the YAML reader (yaml-cpp 0.7) did not finish within 3 s; check the quoting, tags "
                         "('!'), anchors ('&') and the [lists] and {maps}"};
    case core::BoundedEnd::OutOfMemory:
      return YamlRefusal{line, "the YAML reader (yaml-cpp 0.7) ran out of memory (512 MiB) on this text"};
    case core::BoundedEnd::Crashed:
      return YamlRefusal{line, "the YAML reader (yaml-cpp 0.7) crashed on this text"};
  }
  return std::nullopt;
}

}  // namespace voxbench::config
