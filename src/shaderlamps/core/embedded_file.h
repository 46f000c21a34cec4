// A file compiled into the binary (cmake/EmbedShaders.cmake): shaders, example projects.
#pragma once

#include <vector>

namespace shaderlamps {

struct EmbeddedFile {
  const char* name;  // file name without directories
  const char* text;
};

}  // namespace shaderlamps
