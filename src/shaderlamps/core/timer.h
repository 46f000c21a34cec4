// Wall-clock timing of steps, for reports ("time per stage") and debug logs. Benchmarks use
// Google Benchmark instead.
#pragma once

#include <chrono>
#include <string>

namespace shaderlamps {

class Timer {
 public:
  Timer() : start_(std::chrono::steady_clock::now()) {}
  void Restart() { start_ = std::chrono::steady_clock::now(); }
  double ElapsedSeconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

// Measures the lifetime of a scope: logs "label: 12.3 ms" at debug level and, if given,
// adds the seconds to *accumulate_s.
class ScopedTimer {
 public:
  explicit ScopedTimer(std::string label, double* accumulate_s = nullptr);
  ~ScopedTimer();
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  std::string label_;
  double* accumulate_s_;
  Timer timer_;
};

}  // namespace shaderlamps
