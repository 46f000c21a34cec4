// Levelled logging to stderr. The CLI maps --quiet to kWarning and --verbose to kDebug.
// Messages use fmt syntax: LogInfo("read {} triangles", n).
#pragma once

#include <string>
#include <utility>

#include <fmt/format.h>

namespace shaderlamps {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3, kSilent = 4 };

void SetLogLevel(LogLevel level);
LogLevel GetLogLevel();
bool IsLogEnabled(LogLevel level);
void LogMessage(LogLevel level, const std::string& message);

template <typename... Args>
void LogDebug(fmt::format_string<Args...> format, Args&&... args) {
  if (IsLogEnabled(LogLevel::kDebug))
    LogMessage(LogLevel::kDebug, fmt::format(format, std::forward<Args>(args)...));
}
template <typename... Args>
void LogInfo(fmt::format_string<Args...> format, Args&&... args) {
  if (IsLogEnabled(LogLevel::kInfo))
    LogMessage(LogLevel::kInfo, fmt::format(format, std::forward<Args>(args)...));
}
template <typename... Args>
void LogWarning(fmt::format_string<Args...> format, Args&&... args) {
  if (IsLogEnabled(LogLevel::kWarning))
    LogMessage(LogLevel::kWarning, fmt::format(format, std::forward<Args>(args)...));
}
template <typename... Args>
void LogError(fmt::format_string<Args...> format, Args&&... args) {
  if (IsLogEnabled(LogLevel::kError))
    LogMessage(LogLevel::kError, fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace shaderlamps
