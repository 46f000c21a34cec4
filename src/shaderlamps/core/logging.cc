#include "shaderlamps/core/logging.h"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace shaderlamps {
namespace {
std::atomic<int> g_log_level{static_cast<int>(LogLevel::kInfo)};
std::mutex g_log_mutex;

const char* LevelPrefix(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug: return "debug: ";
    case LogLevel::kInfo: return "";
    case LogLevel::kWarning: return "warning: ";
    case LogLevel::kError: return "error: ";
    case LogLevel::kSilent: return "";
  }
  return "";
}
}  // namespace

void SetLogLevel(LogLevel level) { g_log_level = static_cast<int>(level); }
LogLevel GetLogLevel() { return static_cast<LogLevel>(g_log_level.load()); }
bool IsLogEnabled(LogLevel level) { return static_cast<int>(level) >= g_log_level.load(); }

void LogMessage(LogLevel level, const std::string& message) {
  std::lock_guard<std::mutex> lock(g_log_mutex);
  std::fprintf(stderr, "%s%s\n", LevelPrefix(level), message.c_str());
  std::fflush(stderr);
}

}  // namespace shaderlamps
