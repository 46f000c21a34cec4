// Progress for long steps. On a terminal: one bar redrawn in place with rate and ETA. When
// stderr is not a terminal (CI, logs): one line every few seconds. Nothing when the log level
// is above kInfo (--quiet). Advance() may be called from several threads.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace shaderlamps {

struct ProgressOptions {
  // Seconds between lines when stderr is not a terminal.
  double line_interval_s = 5.0;
  // Seconds between redraws on a terminal.
  double redraw_interval_s = 0.1;
};

class ProgressReporter {
 public:
  ProgressReporter(std::string label, int64_t total, ProgressOptions options = {});
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  void Advance(int64_t steps = 1);
  // Prints the final state (once); also called by the destructor.
  void Finish();

  int64_t done() const { return done_.load(); }
  int64_t total() const { return total_; }

  // The text of one progress line, for tests: "label  45% 450/1000  123/s  ETA 4s".
  static std::string FormatLine(const std::string& label, int64_t done, int64_t total,
                                double elapsed_s, bool bar);

 private:
  void MaybePrint(bool force);

  std::string label_;
  int64_t total_;
  ProgressOptions options_;
  bool enabled_;
  bool terminal_;
  std::atomic<int64_t> done_{0};
  std::atomic<bool> finished_{false};
  std::mutex print_mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
};

}  // namespace shaderlamps
