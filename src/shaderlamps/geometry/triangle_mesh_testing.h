// For tests: two meshes compared array by array, so that a failure names the array that
// differs (positions, normals, texture coordinates, triangles, material ids or names).
#pragma once

#include <gtest/gtest.h>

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

}  // namespace shaderlamps
