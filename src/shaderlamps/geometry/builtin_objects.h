// Built-in physical objects (DESIGN.md §7), generated deterministically so the project runs
// without data files. Metres, z up, base on z = 0, centred on the z axis; closed and
// outward-facing; UVs per vertex; material groups named after their procedural textures.
//   vase           surface of revolution, 12 x 12 x 35 cm, ~7,000 triangles (paper §6)
//   palace         Taj-Mahal-like: plinth, hall, arches, domes, minarets; 70 x 70 x 35 cm,
//                  ~21,000 triangles, five material groups (paper §6)
//   wall_occluder  a 1.0 x 0.7 m wall with a box in front (the paper's Figure 6 case)
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "shaderlamps/geometry/triangle_mesh.h"

namespace shaderlamps {

std::vector<std::string> BuiltinObjectNames();

// std::nullopt for an unknown name.
std::optional<TriangleMesh> MakeBuiltinObject(const std::string& name);

TriangleMesh MakeVase();
TriangleMesh MakePalace();
TriangleMesh MakeWallOccluder();

}  // namespace shaderlamps
