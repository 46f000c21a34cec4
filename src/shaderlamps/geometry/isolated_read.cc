#include "shaderlamps/geometry/isolated_read.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <new>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "shaderlamps/core/check.h"
#include "shaderlamps/core/error.h"

namespace shaderlamps {
namespace {

// A TriangleMesh as bytes through the pipe from the child: each array's size, then its
// elements as they lie in memory (the same program on both sides), then the material names.
template <typename T>
void AppendArray(const std::vector<T>& values, std::string* out) {
  const uint64_t size = values.size();
  out->append(reinterpret_cast<const char*>(&size), sizeof(size));
  if (!values.empty()) out->append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}
std::string SerializeMesh(const TriangleMesh& mesh) {
  static_assert(sizeof(Vec3f) == 12 && sizeof(Vec2f) == 8 && sizeof(Vec3i) == 12);
  std::string out;
  AppendArray(mesh.positions, &out);
  AppendArray(mesh.normals, &out);
  AppendArray(mesh.uvs, &out);
  AppendArray(mesh.triangles, &out);
  AppendArray(mesh.material_ids, &out);
  std::vector<uint64_t> lengths;
  std::string names;
  for (const std::string& name : mesh.material_names) {
    lengths.push_back(name.size());
    names += name;
  }
  AppendArray(lengths, &out);
  out += names;
  return out;
}
// The mesh SerializeMesh wrote, or nullopt where `bytes` do not hold one whole.
std::optional<TriangleMesh> DeserializeMesh(std::string_view bytes) {
  const auto take = [&](auto* values) {
    using T = typename std::remove_reference_t<decltype(*values)>::value_type;
    uint64_t size = 0;
    if (bytes.size() < sizeof(size)) return false;
    std::memcpy(&size, bytes.data(), sizeof(size));
    bytes.remove_prefix(sizeof(size));
    if (size > bytes.size() / sizeof(T)) return false;
    values->resize(size);
    if (size > 0) std::memcpy(static_cast<void*>(values->data()), bytes.data(), size * sizeof(T));  // plain numbers
    bytes.remove_prefix(size * sizeof(T));
    return true;
  };
  TriangleMesh mesh;
  std::vector<uint64_t> lengths;
  if (!take(&mesh.positions) || !take(&mesh.normals) || !take(&mesh.uvs) || !take(&mesh.triangles) ||
      !take(&mesh.material_ids) || !take(&lengths)) {
    return std::nullopt;
  }
  for (const uint64_t length : lengths) {
    if (length > bytes.size()) return std::nullopt;
    mesh.material_names.emplace_back(bytes.substr(0, length));
    bytes.remove_prefix(length);
  }
  if (!bytes.empty()) return std::nullopt;
  return mesh;
}

}  // namespace

// Found by fuzzing: Assimp 5.2's FBX reader recursed without end on a mangled property line
// and its Collada reader dereferenced a null pointer, either ending the whole program, and
// its PLY and OFF readers wrote and read past their arrays (mesh_io.cc checks those files
// now, but not every format can be checked before Assimp reads it).
TriangleMesh ReadMeshInChildProcess(const std::string& path, const std::string& reader,
                                    const std::function<TriangleMesh()>& read, double time_limit_s) {
  SL_CHECK_MSG(time_limit_s > 0, "the mesh reader's time limit {} s must be > 0", time_limit_s);
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return read();
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return read();
  }
  if (pid == 0) {
    // The child: one tagged message, then _exit (no atexit handlers, no stdio flushed twice).
    // A crash ends it by its signal, not through a handler the caller installed (a crash
    // reporter's, or AddressSanitizer's, which would exit with a status instead).
    close(fds[0]);
    for (const int crash : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) std::signal(crash, SIG_DFL);
    // The first process the kernel ends when memory runs out: a file that declares more than
    // fits then costs the reader, not the caller or the user's other programs (a process may
    // raise its own score; where it cannot, nothing changes).
    if (const int adj = open("/proc/self/oom_score_adj", O_WRONLY | O_CLOEXEC); adj >= 0) {
      [[maybe_unused]] const ssize_t n = write(adj, "1000", 4);
      close(adj);
    }
    std::string message;
    try {
      message = "M" + SerializeMesh(read());
    } catch (const InputError& e) {
      message = "E" + e.location() + '\0' + e.message();
    } catch (const std::bad_alloc&) {
      message = "A";
    } catch (const std::exception& e) {
      message = std::string("X") + e.what();
    } catch (...) {
      message = "X";
    }
    for (size_t written = 0; written < message.size();) {
      const ssize_t n = write(fds[1], message.data() + written, message.size() - written);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) _exit(3);
      written += static_cast<size_t>(n);
    }
    _exit(0);
  }
  close(fds[1]);
  const std::string which = reader.empty() ? "Assimp's reader" : fmt::format("Assimp's reader ({})", reader);
  // A limit beyond 1e9 s (31 years, infinity among them) is none; the cap keeps the deadline
  // within the clock's range.
  const bool limited = time_limit_s < 1e9;
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline =
      Clock::now() +
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::min(time_limit_s, 1e9)));
  std::string received;
  bool timed_out = false;
  char buffer[1 << 16];
  for (;;) {
    int timeout_ms = -1;  // poll's "no limit"
    if (limited) {
      const double remaining_ms = std::chrono::duration<double, std::milli>(deadline - Clock::now()).count();
      if (remaining_ms <= 0) {
        timed_out = true;
        break;
      }
      timeout_ms = static_cast<int>(std::min(std::ceil(remaining_ms), 1e9));
    }
    pollfd ready{.fd = fds[0], .events = POLLIN, .revents = 0};
    const int polled = poll(&ready, 1, timeout_ms);
    if (polled < 0 && errno == EINTR) continue;
    if (polled == 0) continue;  // the deadline, checked above
    // Readable, or poll failed otherwise (no memory for it): a read that may block.
    const ssize_t n = ::read(fds[0], buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    received.append(buffer, static_cast<size_t>(n));
  }
  close(fds[0]);
  if (timed_out) kill(pid, SIGKILL);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    throw FileError(path, fmt::format("cannot read mesh: {} did not finish within {:g} s and was stopped; the file "
                                      "is broken (the reader caught in a loop) or too large to read in that time",
                                      which, time_limit_s));
  }
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) {  // not by a fault of its own, nor by us
    throw FileError(path, fmt::format("cannot read mesh: {} was killed (signal 9) while reading it: by the system "
                                      "when out of memory (the file may hold or declare more than fits), or by "
                                      "another process",
                                      which));
  }
  if (WIFSIGNALED(status)) {
    throw FileError(path, fmt::format("cannot read mesh: {} crashed on it (signal {}, {}); the file is broken or "
                                      "holds what that reader cannot take",
                                      which, WTERMSIG(status), strsignal(WTERMSIG(status))));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || received.empty()) {
    throw FileError(path, fmt::format("cannot read mesh: {} ended without a result (exit status {}); the file is "
                                      "broken or holds what that reader cannot take",
                                      which, WIFEXITED(status) ? WEXITSTATUS(status) : -1));
  }
  const char tag = received[0];
  const std::string_view rest = std::string_view(received).substr(1);
  if (tag == 'E') {
    const size_t split = rest.find('\0');
    throw InputError(std::string(rest.substr(0, split)),
                     split == std::string_view::npos ? std::string() : std::string(rest.substr(split + 1)));
  }
  if (tag == 'A') {
    throw FileError(path, fmt::format("cannot read mesh: {} ran out of memory on it; the file is broken (it declares "
                                      "more than it holds) or too large for this machine's memory",
                                      which));
  }
  if (tag == 'X') throw std::runtime_error(std::string(rest));
  std::optional<TriangleMesh> mesh = DeserializeMesh(rest);
  SL_CHECK_MSG(tag == 'M' && mesh.has_value(), "the mesh reader's child process sent {} bytes that hold no mesh",
               received.size());
  return std::move(*mesh);
}

}  // namespace shaderlamps
