#include "shaderlamps/core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "shaderlamps/core/error.h"

namespace shaderlamps {
namespace {

std::string TempPathFor(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return fmt::format("{}.tmp.{}.{}", path, static_cast<long>(::getpid()), counter++);
}

void FsyncPath(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return;  // Best effort for directories on file systems that refuse it.
  ::fsync(fd);
  ::close(fd);
}

void CommitTemp(const std::string& temp_path, const std::string& path) {
  FsyncPath(temp_path, /*directory=*/false);
  if (std::rename(temp_path.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temp_path.c_str());
    throw FileError(path, "cannot write file: " + reason);
  }
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  FsyncPath(parent.empty() ? "." : parent.string(), /*directory=*/true);
}

}  // namespace

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  WriteFileAtomicallyWith(path, [&](const std::string& temp_path) {
    const int fd = ::open(temp_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) throw FileError(path, fmt::format("cannot create file: {}", std::strerror(errno)));
    size_t written = 0;
    while (written < contents.size()) {
      const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
      if (n < 0) {
        if (errno == EINTR) continue;
        const std::string reason = std::strerror(errno);
        ::close(fd);
        throw FileError(path, "cannot write file: " + reason);
      }
      written += static_cast<size_t>(n);
    }
    if (::fsync(fd) != 0 || ::close(fd) != 0) {
      throw FileError(path, fmt::format("cannot write file: {}", std::strerror(errno)));
    }
  });
}

void WriteFileAtomicallyWith(const std::string& path,
                             const std::function<void(const std::string& temp_path)>& write) {
  const std::string temp_path = TempPathFor(path);
  try {
    write(temp_path);
  } catch (...) {
    std::remove(temp_path.c_str());
    throw;
  }
  CommitTemp(temp_path, path);
}

std::string RegularFileProblem(const std::string& path, std::string_view expected) {
  std::error_code ec;
  switch (std::filesystem::status(path, ec).type()) {
    case std::filesystem::file_type::regular: return "";
    case std::filesystem::file_type::directory: return fmt::format("is a directory, expected {}", expected);
    case std::filesystem::file_type::not_found: return "cannot open: no such file";
    case std::filesystem::file_type::none:  // status failed otherwise: a directory on the way not searchable, ...
      return fmt::format("cannot open: {}", ec.message());
    default: return fmt::format("is not a regular file (a pipe, device or socket), expected {}", expected);
  }
}

void CheckRegularFile(const std::string& path, std::string_view expected) {
  const std::string problem = RegularFileProblem(path, expected);
  if (!problem.empty()) throw FileError(path, problem);
}

std::string ReadFileToString(const std::string& path) {
  CheckRegularFile(path, "a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, fmt::format("cannot open file: {}", std::strerror(errno)));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw FileError(path, "read error");
  return buffer.str();
}

}  // namespace shaderlamps
