#include "shaderlamps/core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>

#include "shaderlamps/core/logging.h"

namespace shaderlamps {
namespace {
double SecondsBetween(std::chrono::steady_clock::time_point a,
                      std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

std::string FormatDuration(double seconds) {
  if (seconds < 60) return fmt::format("{:.0f}s", seconds);
  if (seconds < 3600) return fmt::format("{:.0f}m{:02.0f}s", std::floor(seconds / 60), std::fmod(seconds, 60));
  return fmt::format("{:.0f}h{:02.0f}m", std::floor(seconds / 3600), std::fmod(seconds / 60, 60));
}
}  // namespace

ProgressReporter::ProgressReporter(std::string label, int64_t total, ProgressOptions options)
    : label_(std::move(label)),
      total_(std::max<int64_t>(total, 0)),
      options_(options),
      enabled_(IsLogEnabled(LogLevel::kInfo)),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

ProgressReporter::~ProgressReporter() { Finish(); }

std::string ProgressReporter::FormatLine(const std::string& label, int64_t done, int64_t total,
                                         double elapsed_s, bool bar) {
  const double fraction = total > 0 ? std::clamp(double(done) / double(total), 0.0, 1.0) : 1.0;
  const double rate = elapsed_s > 0 ? double(done) / elapsed_s : 0.0;
  std::string line = label;
  if (bar) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth + 0.5);
    line += " [" + std::string(filled, '#') + std::string(kWidth - filled, ' ') + "]";
  }
  line += fmt::format(" {:3.0f}% {}/{}", fraction * 100.0, done, total);
  if (rate > 0) line += fmt::format("  {:.3g}/s", rate);
  if (done < total && rate > 0) {
    line += "  ETA " + FormatDuration(double(total - done) / rate);
  } else if (done >= total) {
    line += "  in " + FormatDuration(elapsed_s);
  }
  return line;
}

void ProgressReporter::Advance(int64_t steps) {
  done_ += steps;
  if (enabled_) MaybePrint(false);
}

void ProgressReporter::MaybePrint(bool force) {
  std::unique_lock<std::mutex> lock(print_mutex_, std::try_to_lock);
  if (!lock.owns_lock() && !force) return;
  if (!lock.owns_lock()) lock.lock();
  const auto now = std::chrono::steady_clock::now();
  const double interval = terminal_ ? options_.redraw_interval_s : options_.line_interval_s;
  if (!force && SecondsBetween(last_print_, now) < interval) return;
  last_print_ = now;
  const std::string line =
      FormatLine(label_, std::min(done_.load(), total_), total_, SecondsBetween(start_, now),
                 terminal_);
  if (terminal_) {
    std::fprintf(stderr, "\r%s\033[K%s", line.c_str(), force ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

void ProgressReporter::Finish() {
  if (finished_.exchange(true)) return;
  if (enabled_) MaybePrint(true);
}

}  // namespace shaderlamps
