#include "shaderlamps/core/error.h"

#include <fmt/format.h>

namespace shaderlamps {

InputError::InputError(std::string location, std::string message)
    : std::runtime_error(location.empty() ? message : location + ": " + message),
      location_(std::move(location)),
      message_(std::move(message)) {}

InputError FileError(const std::string& file, const std::string& message) {
  return InputError(file, message);
}

InputError LineError(const std::string& file, int line, const std::string& message) {
  return InputError(fmt::format("{}:{}", file, line), message);
}

InputError JsonError(const std::string& file, const std::string& json_path,
                     const std::string& message) {
  return InputError(fmt::format("{}: at {}", file, json_path.empty() ? "/" : json_path),
                    message);
}

}  // namespace shaderlamps
