#include "shaderlamps/geometry/isolated_read.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <algorithm>
#include <fstream>
#include <functional>
#include <new>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "shaderlamps/core/error.h"
#include "shaderlamps/geometry/builtin_objects.h"
#include "shaderlamps/geometry/triangle_mesh_testing.h"

namespace shaderlamps {
namespace {

// The error ReadMeshInChildProcess throws for `read`, or "" if it returned a mesh.
std::string ChildError(const std::function<TriangleMesh()>& read) {
  try {
    ReadMeshInChildProcess("model.dae", "Collada Importer", read);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The mesh comes back from the child array by array, material names included, also with
// the optional arrays empty.
TEST(ReadMeshInChildProcess, ReturnsTheMeshTheChildRead) {
  TriangleMesh vase = MakeVase();
  vase.material_names.push_back("a second group, with\ta tab and \xc3\xa9");
  for (const bool with_optional_arrays : {true, false}) {
    TriangleMesh sent = vase;
    if (!with_optional_arrays) sent.normals.clear(), sent.uvs.clear();
    ASSERT_EQ(sent.has_normals(), with_optional_arrays);
    ExpectSameMesh(ReadMeshInChildProcess("vase.ply", "", [&] { return sent; }), sent);
  }
  EXPECT_EQ(ReadMeshInChildProcess("empty.ply", "", [] { return TriangleMesh(); }).num_vertices(), 0u);
}

// A crash ends only the child, whatever handler the caller installed for the signal.
TEST(ReadMeshInChildProcess, ACrashInTheChildIsAnErrorNamingTheReaderAndTheSignal) {
  EXPECT_EQ(ChildError([]() -> TriangleMesh {
              std::raise(SIGSEGV);
              return {};
            }),
            "model.dae: cannot read mesh: Assimp's reader (Collada Importer) crashed on it (signal 11, "
            "Segmentation fault); the file is broken or holds what that reader cannot take");
  EXPECT_EQ(ChildError([]() -> TriangleMesh { std::abort(); }),
            "model.dae: cannot read mesh: Assimp's reader (Collada Importer) crashed on it (signal 6, Aborted); the "
            "file is broken or holds what that reader cannot take");
  const auto previous = std::signal(SIGSEGV, [](int) { std::_Exit(0); });  // a handler that would hide it
  EXPECT_EQ(ChildError([]() -> TriangleMesh {
              std::raise(SIGSEGV);
              return {};
            }),
            "model.dae: cannot read mesh: Assimp's reader (Collada Importer) crashed on it (signal 11, "
            "Segmentation fault); the file is broken or holds what that reader cannot take");
  std::signal(SIGSEGV, previous);
  EXPECT_EQ(ChildError([]() -> TriangleMesh {
              std::raise(SIGKILL);  // as the out-of-memory killer ends a process
              return {};
            }),
            "model.dae: cannot read mesh: Assimp's reader (Collada Importer) was killed (signal 9) while reading "
            "it: by the system when out of memory (the file may hold or declare more than fits), or by another "
            "process");
  EXPECT_EQ(ChildError([]() -> TriangleMesh { std::_Exit(7); }),
            "model.dae: cannot read mesh: Assimp's reader (Collada Importer) ended without a result (exit status "
            "7); the file is broken or holds what that reader cannot take");
}

// What the child throws arrives as it was thrown.
TEST(ReadMeshInChildProcess, ErrorsInTheChildArriveWhole) {
  try {
    ReadMeshInChildProcess("m.obj", "", []() -> TriangleMesh { throw LineError("m.obj", 12, "a bad face"); });
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location(), "m.obj:12");
    EXPECT_EQ(e.message(), "a bad face");
  }
  try {
    ReadMeshInChildProcess("m.obj", "", []() -> TriangleMesh { throw std::logic_error("a bug"); });
    FAIL() << "expected a runtime_error";
  } catch (const InputError&) {
    FAIL() << "a bug is not bad input";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "a bug");
  }
}

// A reader that runs out of memory (a file declaring more than fits) is an error naming the
// file and the reader, as a crash is; and the kernel ends the child first when the system
// runs out: its oom_score_adj, read in the child, comes back as the mesh's vertex count.
TEST(ReadMeshInChildProcess, ReadersOutOfMemoryAreErrorsNamingTheReader) {
  EXPECT_EQ(ChildError([]() -> TriangleMesh { throw std::bad_alloc(); }),
            "model.dae: cannot read mesh: Assimp's reader (Collada Importer) ran out of memory on it; the file is "
            "broken (it declares more than it holds) or too large for this machine's memory");
  if (std::ifstream("/proc/self/oom_score_adj").fail()) GTEST_SKIP() << "no /proc/self/oom_score_adj";
  const TriangleMesh received = ReadMeshInChildProcess("model.dae", "", [] {
    int adj = 0;
    std::ifstream("/proc/self/oom_score_adj") >> adj;
    TriangleMesh mesh;
    mesh.positions.resize(static_cast<size_t>(std::max(adj, 0)));
    return mesh;
  });
  EXPECT_EQ(received.num_vertices(), 1000u);
  int here = -1;
  std::ifstream("/proc/self/oom_score_adj") >> here;
  EXPECT_NE(here, 1000) << "the caller's own score is left as it was";
}

// A reader that never finishes, waiting or busy, is stopped at the limit and reaped; one that
// finishes within it returns its mesh.
TEST(ReadMeshInChildProcess, AReaderPastItsTimeLimitIsStoppedAndNamed) {
  const std::string stopped =
      "model.dae: cannot read mesh: Assimp's reader (Collada Importer) did not finish within 0.2 s and was stopped; "
      "the file is broken (the reader caught in a loop) or too large to read in that time";
  const auto waiting = []() -> TriangleMesh {
    for (;;) pause();
  };
  const auto busy = []() -> TriangleMesh {
    volatile uint64_t spins = 0;
    for (;;) spins = spins + 1;
  };
  const std::function<TriangleMesh()> never_finishing[] = {waiting, busy};
  for (const std::function<TriangleMesh()>& read : never_finishing) {
    try {
      ReadMeshInChildProcess("model.dae", "Collada Importer", read, 0.2);
      FAIL() << "expected an InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), stopped);
    }
    errno = 0;
    EXPECT_EQ(waitpid(-1, nullptr, WNOHANG), -1) << "a child is left";
    EXPECT_EQ(errno, ECHILD);
  }
  const TriangleMesh vase = MakeVase();
  const TriangleMesh received = ReadMeshInChildProcess(
      "vase.ply", "",
      [&] {
        usleep(50'000);
        return vase;
      },
      30.0);
  EXPECT_EQ(received.positions, vase.positions);
  EXPECT_EQ(received.triangles, vase.triangles);
}

}  // namespace
}  // namespace shaderlamps
