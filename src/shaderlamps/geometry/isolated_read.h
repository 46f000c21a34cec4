// Reading a mesh in a child process: a crash inside the reader (Assimp's, on a broken file)
// ends the child, and the caller gets an InputError naming the file, the reader and the
// signal. Used by ImportMesh (mesh_io.h, MeshImportOptions::isolate_reader).
#pragma once

#include <functional>
#include <string>

#include "shaderlamps/geometry/triangle_mesh.h"

namespace shaderlamps {

// Runs `read` in a child process (fork) and returns the mesh it sent back through a pipe. An
// InputError `read` throws is thrown here with the same location and message; another
// exception as std::runtime_error with its what(). If the child ends by a signal (the crash
// signals are reset to their defaults in it first, so that no handler the caller installed
// runs there), or exits without a result, throws an InputError naming `path`, `reader` (a
// description of the reader, may be empty) and the signal or exit status. Nothing `read`
// writes in memory reaches the caller. Where the system cannot fork, `read` runs here.
TriangleMesh ReadMeshInChildProcess(const std::string& path, const std::string& reader,
                                    const std::function<TriangleMesh()>& read);

}  // namespace shaderlamps
