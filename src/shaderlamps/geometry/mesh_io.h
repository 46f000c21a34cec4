// Mesh files through Assimp: OBJ, PLY, STL, glTF/GLB, OFF, 3DS, Collada and the other formats
// it reads. Node transforms are baked in, polygons triangulated, points and lines dropped.
// The importer converts to the project's world convention (metres, z up) with the options
// below; it never returns NaN positions. Export writes PLY, OBJ (+ .mtl), STL or GLB.
#pragma once

#include <string>

#include "shaderlamps/geometry/triangle_mesh.h"

namespace shaderlamps {

enum class UpAxis { kZ, kY };

struct MeshImportOptions {
  // Multiplies positions (0.001 for files in millimetres). Must be finite and > 0.
  double unit_scale = 1.0;
  // The axis that is up in the file; kY files (glTF, most DCC exports) are rotated to z up.
  UpAxis up_axis = UpAxis::kZ;
};

// Throws InputError naming `path` if the file cannot be read, is not a mesh, contains no
// triangles or contains non-finite coordinates.
TriangleMesh ImportMesh(const std::string& path, const MeshImportOptions& options = {});

// Writes atomically; the format follows the extension (.ply, .obj, .stl, .glb).
void ExportMesh(const std::string& path, const TriangleMesh& mesh);

}  // namespace shaderlamps
