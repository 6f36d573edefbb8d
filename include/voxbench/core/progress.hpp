#pragma once
// voxbench::core progress reporting for long work.
//
// Progress draws a one-line bar with done/total, a label and an ETA when the stream is a
// terminal, and writes plain, throttled log lines otherwise. Not thread-safe: call from one thread.
#include <chrono>
#include <cstdio>
#include <string>

namespace voxbench::core {

class Progress {
 public:
  /// `out` is borrowed (usually stderr; nullptr: silent). Work is measured in any unit (e.g.
  /// seconds of planning budget). `alreadyDone` is work finished before (resume): it shows in
  /// the bar but not in the rate used for the ETA.
  Progress(std::FILE* out, double total, double alreadyDone = 0);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Sets what is being worked on now (e.g. "SE2 problem 3/25 RRTstar run 2").
  void setLabel(std::string label);
  /// Marks `n` more units done and redraws (throttled).
  void advance(double n = 1);
  /// Prints a message above the bar without breaking it.
  void message(const std::string& line);
  /// Ends the bar with a final line.
  void finish();

  [[nodiscard]] double done() const noexcept { return done_; }
  [[nodiscard]] bool isTerminal() const noexcept { return tty_; }
  /// Seconds left at the current rate; negative when not yet known.
  [[nodiscard]] double etaSeconds() const;

 private:
  void draw(bool force);
  std::FILE* out_;
  double total_, done_, startDone_;
  std::string label_;
  bool tty_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, lastDraw_;
};

/// "1h02m", "3m05s", "12s" for a number of seconds; "?" when negative.
[[nodiscard]] std::string formatDuration(double seconds);

}  // namespace voxbench::core
