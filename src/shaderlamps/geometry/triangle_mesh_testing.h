// For tests: two meshes compared array by array, so that a failure names the array that
// differs (positions, normals, texture coordinates, triangles, material ids or names); a
// mesh's signed volume; the error ImportMesh gives on a file.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "shaderlamps/core/error.h"
#include "shaderlamps/geometry/mesh_io.h"
#include "shaderlamps/geometry/triangle_mesh.h"

namespace shaderlamps {

inline void ExpectSameMesh(const TriangleMesh& actual, const TriangleMesh& expected) {
  EXPECT_EQ(actual.positions, expected.positions);
  EXPECT_EQ(actual.normals, expected.normals);
  EXPECT_EQ(actual.uvs, expected.uvs);
  EXPECT_EQ(actual.triangles, expected.triangles);
  EXPECT_EQ(actual.material_ids, expected.material_ids);
  EXPECT_EQ(actual.material_names, expected.material_names);
}

// The volume a closed mesh encloses, positive where its triangles wind counter-clockwise seen
// from outside (the sum of the signed tetrahedra its triangles span with the origin).
inline double SignedVolume(const TriangleMesh& mesh) {
  double volume = 0;
  for (const Vec3i& t : mesh.triangles) {
    volume += mesh.positions[t[0]].cast<double>().dot(
                  mesh.positions[t[1]].cast<double>().cross(mesh.positions[t[2]].cast<double>())) / 6;
  }
  return volume;
}

// The text of the InputError ImportMesh(path) throws, "no error" where it reads the file.
inline std::string ImportMeshError(const std::string& path) {
  try {
    ImportMesh(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace shaderlamps
