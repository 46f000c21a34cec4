// Shared by the fuzz targets: loaders take paths, so each input is written to a file first.
// Each target logs its inputs where SL_FUZZ_LOG names a file, so that a campaign's every
// input can be replayed in one process under valgrind (replay_main.cc), which sees what
// ASan cannot: reads and writes out of bounds inside libraries built without it (Assimp).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace shaderlamps::fuzz {

// Appends the input to SL_FUZZ_LOG's file, if set, as its size (4 bytes, little-endian) and
// its bytes, flushed before the input runs so that a crash keeps it.
inline void LogInput(const uint8_t* data, size_t size) {
  static FILE* log = [] {
    const char* path = std::getenv("SL_FUZZ_LOG");
    return path != nullptr ? std::fopen(path, "ab") : nullptr;
  }();
  if (log == nullptr) return;
  const uint32_t n = static_cast<uint32_t>(size);
  const unsigned char bytes[4] = {static_cast<unsigned char>(n), static_cast<unsigned char>(n >> 8),
                                  static_cast<unsigned char>(n >> 16), static_cast<unsigned char>(n >> 24)};
  std::fwrite(bytes, 1, 4, log);
  if (size > 0) std::fwrite(data, 1, size, log);
  std::fflush(log);
}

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
