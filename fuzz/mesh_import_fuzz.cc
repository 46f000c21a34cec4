// Fuzzes ImportMesh + RepairMesh. The first byte picks the format (its extension); the rest is
// the file. Besides the formats ImportMesh checks, the three others users bring most (Collada
// from SketchUp, FBX, 3DS), which Assimp reads only under their own extensions.
#include "fuzz_util.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/geometry/mesh_io.h"
#include "shaderlamps/geometry/mesh_repair.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  shaderlamps::fuzz::LogInput(data, size);
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".stl", ".obj", ".ply", ".off", ".gltf", ".glb", ".dae", ".fbx", ".3ds"};
  constexpr size_t kFormats = sizeof(kExtensions) / sizeof(kExtensions[0]);
  const std::string path = shaderlamps::fuzz::WriteInput(data + 1, size - 1, kExtensions[data[0] % kFormats]);
  try {
    shaderlamps::MeshImportOptions options;
    options.isolate_reader = false;  // a crash inside Assimp is what the fuzzer is to see
    shaderlamps::TriangleMesh mesh = shaderlamps::ImportMesh(path, options);
    shaderlamps::RepairMesh(&mesh);
  } catch (const shaderlamps::InputError&) {
  }
  return 0;
}
