// The subcommands of the `shaderlamps` binary. Each returns the process exit code and throws
// InputError for bad input (main() prints it as one line and exits 1).
#pragma once

#include <string>

#include "shaderlamps/geometry/mesh_io.h"

namespace shaderlamps {

struct InspectOptions {
  std::string path;  // a mesh file or a project .json
  bool json = false;
  MeshImportOptions import;
};

struct DemoOptions {
  std::string out_dir = "out/demo";
  bool quick = false;
};

int RunInspect(const InspectOptions& options);
int RunDemo(const DemoOptions& options);

}  // namespace shaderlamps
