#include "voxbench/core/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace voxbench::core {

std::string formatDuration(double seconds) {
  if (seconds < 0 || !std::isfinite(seconds)) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  } else if (s >= 60) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lds", s);
  }
  return buf;
}

Progress::Progress(std::FILE* out, double total, double alreadyDone)
    : out_(out),
      total_(total),
      done_(alreadyDone),
      startDone_(alreadyDone),
      tty_(out != nullptr && isatty(fileno(out)) != 0),
      start_(std::chrono::steady_clock::now()),
      lastDraw_(start_ - std::chrono::hours(1)) {}

Progress::~Progress() {
  if (!finished_) finish();
}

void Progress::setLabel(std::string label) {
  label_ = std::move(label);
  draw(false);
}

void Progress::advance(double n) {
  done_ = std::min(total_, done_ + n);
  draw(done_ >= total_);
}

double Progress::etaSeconds() const {
  const double fresh = done_ - startDone_;
  if (fresh <= 0) return -1.0;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return elapsed / fresh * (total_ - done_);
}

void Progress::message(const std::string& line) {
  if (!out_) return;
  if (tty_) std::fprintf(out_, "\r\033[2K");
  std::fprintf(out_, "%s\n", line.c_str());
  if (tty_) draw(true);
  std::fflush(out_);
}

void Progress::draw(bool force) {
  if (!out_) return;
  const auto now = std::chrono::steady_clock::now();
  const auto minGap = tty_ ? std::chrono::milliseconds(100) : std::chrono::milliseconds(5000);
  if (!force && now - lastDraw_ < minGap) return;
  lastDraw_ = now;
  const double frac = total_ > 0 ? done_ / total_ : 1.0;
  const std::string eta = formatDuration(etaSeconds());
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (tty_) {
    constexpr int kWidth = 28;
    const int filled = static_cast<int>(frac * kWidth);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '-');
    std::fprintf(out_, "\r\033[2K[%s] %3.0f%%  elapsed %s  ETA %s  %s", bar.c_str(), frac * 100.0,
                 formatDuration(elapsed).c_str(), eta.c_str(), label_.c_str());
  } else {
    std::fprintf(out_, "progress %.0f%% elapsed %s ETA %s: %s\n", frac * 100.0,
                 formatDuration(elapsed).c_str(), eta.c_str(), label_.c_str());
  }
  std::fflush(out_);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (!out_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (tty_) std::fprintf(out_, "\r\033[2K");
  std::fprintf(out_, "finished in %s\n", formatDuration(elapsed).c_str());
  std::fflush(out_);
}

}  // namespace voxbench::core
