// Fuzzes ImportMesh + RepairMesh. The first byte picks the format (its extension); the rest is
// the file. Besides the formats ImportMesh checks, the three others users bring most (Collada
// from SketchUp, FBX, 3DS), which Assimp reads only under their own extensions.
//
// An oracle for ASCII STL (Assimp's rule: begins with "solid", and its size is not 84 + 50 x
// the count at byte 80): a file ImportMesh takes has one triangle per "facet" word, the
// facets counted here independently of the check in mesh_io.cc. A facet Assimp dropped, or
// vertices it shifted into a made-up one, aborts.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "fuzz_util.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/geometry/mesh_io.h"
#include "shaderlamps/geometry/mesh_repair.h"

namespace {

// The number of "facet" words in `file` that are not a solid's name (the word after "solid")
// nor on an "endsolid" line, or -1 where Assimp would not read `file` as ASCII STL.
long AsciiStlFacets(std::string_view file) {
  if (file.size() >= 84) {
    uint32_t count = 0;
    std::memcpy(&count, file.data() + 80, sizeof(count));
    if (uint32_t{84} + uint32_t{50} * count == file.size()) return -1;
  }
  const size_t first = file.find_first_not_of(" \t");
  if (first == std::string_view::npos || file.substr(first, 5) != "solid") return -1;
  long facets = 0;
  bool name_next = false, in_endsolid_line = false;
  for (size_t at = 0; at < file.size();) {
    if (file[at] == '\n') in_endsolid_line = name_next = false;
    if (std::strchr(" \t\r\n\f\v", file[at]) != nullptr) {
      ++at;
      continue;
    }
    size_t end = at;
    while (end < file.size() && std::strchr(" \t\r\n\f\v", file[end]) == nullptr) ++end;
    const std::string_view word = file.substr(at, end - at);
    if (!in_endsolid_line && !name_next && word == "facet") ++facets;
    name_next = word == "solid";
    if (word.substr(0, 8) == "endsolid") in_endsolid_line = true;
    at = end;
  }
  return facets;
}

}  // namespace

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
    if (data[0] % kFormats == 0) {
      const long facets = AsciiStlFacets(std::string_view(reinterpret_cast<const char*>(data + 1), size - 1));
      if (facets >= 0 && static_cast<long>(mesh.num_triangles()) != facets) {
        std::fprintf(stderr, "ASCII STL of %ld facets read as %zu triangles\n", facets, mesh.num_triangles());
        std::abort();
      }
    }
    shaderlamps::RepairMesh(&mesh);
  } catch (const shaderlamps::InputError&) {
  }
  return 0;
}
