// Errors caused by bad input (a file, a key, a value the user gave). They name where the
// problem is — file and line, or file and JSON path — and what was expected, so that main()
// can print one clear line and exit non-zero. Programmer errors use SL_CHECK (check.h).
#pragma once

#include <stdexcept>
#include <string>

namespace shaderlamps {

class InputError : public std::runtime_error {
 public:
  // `location` is "file", "file:line" or "file: at /json/path"; `message` says what is wrong
  // and what was expected.
  InputError(std::string location, std::string message);

  const std::string& location() const { return location_; }
  const std::string& message() const { return message_; }

 private:
  std::string location_;
  std::string message_;
};

// Convenience constructors for the usual locations.
InputError FileError(const std::string& file, const std::string& message);
InputError LineError(const std::string& file, int line, const std::string& message);
InputError JsonError(const std::string& file, const std::string& json_path,
                     const std::string& message);

}  // namespace shaderlamps
