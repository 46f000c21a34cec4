#include "shaderlamps/geometry/triangle_mesh.h"

#include <gtest/gtest.h>

#include "shaderlamps/geometry/triangle_mesh_testing.h"

namespace shaderlamps {
namespace {

// A closed tetrahedron, counter-clockwise from outside, with its corner normals pointing out.
TriangleMesh Tetrahedron() {
  TriangleMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  mesh.material_ids = {0, 0, 0, 0};
  mesh.material_names = {"m"};
  const Vec3f centre(0.25f, 0.25f, 0.25f);
  for (const Vec3f& p : mesh.positions) mesh.normals.push_back((p - centre).normalized());
  return mesh;
}

// A rotation keeps the outside; a mirror (a negative scale) moves every point and normal to
// its mirror image and reverses the winding, so the solid keeps its outside and each corner's
// normal still points out of it (what ImportMesh relies on for a left-handed FBX file).
TEST(TriangleMesh, TransformKeepsTheOutsideThroughAMirror) {
  const Rigid3d quarter_turn(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vec3d::UnitX())), Vec3d(1, 2, 3));
  for (const double scale : {2.0, -2.0}) {
    SCOPED_TRACE(scale);
    TriangleMesh mesh = Tetrahedron();
    mesh.Transform(quarter_turn, scale);
    EXPECT_NEAR(SignedVolume(mesh), 8.0 / 6, 1e-5);  // |scale|^3 times the tetrahedron's
    const Vec3f centre = (quarter_turn * (scale * Vec3d(0.25, 0.25, 0.25))).cast<float>();
    for (size_t v = 0; v < mesh.num_vertices(); ++v) {
      EXPECT_NEAR(mesh.normals[v].dot((mesh.positions[v] - centre).normalized()), 1.0f, 1e-5f) << v;
    }
    for (size_t t = 0; t < mesh.num_triangles(); ++t) {
      const Vec3f outward = (mesh.positions[mesh.triangles[t][0]] - centre).normalized();
      EXPECT_GT(mesh.FaceNormal(t).dot(outward), 0.0f) << t;
    }
  }
}

}  // namespace
}  // namespace shaderlamps
