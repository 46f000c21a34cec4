// Fuzzes ImportMesh + RepairMesh. The first byte picks the format; the rest is the file.
#include "fuzz_util.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/geometry/mesh_io.h"
#include "shaderlamps/geometry/mesh_repair.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  shaderlamps::fuzz::LogInput(data, size);
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".stl", ".obj", ".ply", ".off", ".gltf", ".glb"};
  const std::string path = shaderlamps::fuzz::WriteInput(data + 1, size - 1, kExtensions[data[0] % 6]);
  try {
    shaderlamps::TriangleMesh mesh = shaderlamps::ImportMesh(path);
    shaderlamps::RepairMesh(&mesh);
  } catch (const shaderlamps::InputError&) {
  }
  return 0;
}
