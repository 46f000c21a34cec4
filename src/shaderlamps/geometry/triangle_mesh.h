// TriangleMesh: indexed triangles with optional per-vertex normals and UVs, and a material
// group per triangle (index into material_names). Positions in the object's frame, metres
// unless an importer was told otherwise. Triangles wind counter-clockwise seen from outside
// (the normal is (v1 - v0) x (v2 - v0)).
#pragma once

#include <string>
#include <vector>

#include "shaderlamps/geometry/rigid3.h"
#include "shaderlamps/geometry/types.h"

namespace shaderlamps {

struct TriangleMesh {
  std::vector<Vec3f> positions;
  std::vector<Vec3f> normals;  // empty or one per vertex, unit length
  std::vector<Vec2f> uvs;      // empty or one per vertex
  std::vector<Vec3i> triangles;
  std::vector<int> material_ids;            // one per triangle
  std::vector<std::string> material_names;  // at least one if there are triangles

  size_t num_vertices() const { return positions.size(); }
  size_t num_triangles() const { return triangles.size(); }
  bool has_normals() const { return !normals.empty(); }
  bool has_uvs() const { return !uvs.empty(); }

  Box3d Bounds() const;
  // Unit face normal of triangle i; zero for a degenerate triangle.
  Vec3f FaceNormal(size_t i) const;
  double TriangleArea(size_t i) const;
  double SurfaceArea() const;

  // Applies p -> b_from_a * (scale * p) to positions and n -> b_from_a.rotation * sign(scale) n
  // to normals; a negative scale (a mirror) also reverses each triangle's winding, so that
  // triangles stay counter-clockwise seen from outside.
  void Transform(const Rigid3d& b_from_a, double scale = 1.0);
  // Appends `other`, merging material groups by name.
  void Append(const TriangleMesh& other);
  // Index of the material group `name`, added if missing.
  int MaterialIndex(const std::string& name);

  // Checks the invariants above (sizes, index ranges, finite values); throws CheckError.
  void Validate() const;
};

}  // namespace shaderlamps
