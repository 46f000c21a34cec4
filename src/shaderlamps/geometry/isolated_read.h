// Reading a mesh in a child process: a crash inside the reader (Assimp's, on a broken file)
// ends the child, and the caller gets an InputError naming the file, the reader and the
// signal; a reader caught in a loop is ended at a time limit. Used by ImportMesh (mesh_io.h,
// MeshImportOptions::isolate_reader).
#pragma once

#include <functional>
#include <limits>
#include <string>

#include "shaderlamps/geometry/triangle_mesh.h"

namespace shaderlamps {

// Runs `read` in a child process (fork) and returns the mesh it sent back through a pipe. An
// InputError `read` throws is thrown here with the same location and message; a
// std::bad_alloc as an InputError naming `path` and `reader` (out of memory); another
// exception as std::runtime_error with its what(). If the child ends by a signal (the crash
// signals are reset to their defaults in it first, so that no handler the caller installed
// runs there), or exits without a result, throws an InputError naming `path`, `reader` (a
// description of the reader, may be empty) and the signal or exit status. The child is the
// first process the kernel ends when the system runs out of memory (its oom_score_adj is
// 1000): that arrives as SIGKILL's InputError, which says so. Nothing `read` writes in memory
// reaches the caller. If the child has not sent its whole result within `time_limit_s`
// seconds (> 0; infinity: no limit), it is killed (SIGKILL, and reaped) and an InputError
// naming `path`, `reader` and the limit is thrown. Where the system cannot fork, `read` runs
// here, without a limit.
TriangleMesh ReadMeshInChildProcess(const std::string& path, const std::string& reader,
                                    const std::function<TriangleMesh()>& read,
                                    double time_limit_s = std::numeric_limits<double>::infinity());

}  // namespace shaderlamps
