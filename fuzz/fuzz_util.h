// Shared by the fuzz targets: loaders take paths, so each input is written to a file first.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace shaderlamps::fuzz {

// Writes the input to a per-process temporary file with the given extension.
inline std::string WriteInput(const uint8_t* data, size_t size, const std::string& extension) {
  const std::string path = "/tmp/sl_fuzz_" + std::to_string(::getpid()) + extension;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return path;
  if (size > 0) std::fwrite(data, 1, size, f);
  std::fclose(f);
  return path;
}

}  // namespace shaderlamps::fuzz
