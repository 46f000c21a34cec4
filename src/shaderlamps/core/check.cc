#include "shaderlamps/core/check.h"

#include <cstring>

namespace shaderlamps::internal {

void ThrowCheckError(const char* file, int line, const char* expression,
                     const std::string& detail) {
  // Keep only the path below src/ so messages are stable across checkouts.
  const char* short_file = std::strstr(file, "shaderlamps/");
  if (short_file == nullptr) short_file = file;
  std::string message = fmt::format("{}:{}: check failed: {}", short_file, line, expression);
  if (!detail.empty()) message += fmt::format(" ({})", detail);
  throw CheckError(message);
}

}  // namespace shaderlamps::internal
