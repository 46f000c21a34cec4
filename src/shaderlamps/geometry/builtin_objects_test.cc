#include "shaderlamps/geometry/builtin_objects.h"

#include <gtest/gtest.h>

#include "shaderlamps/geometry/mesh_repair.h"

namespace shaderlamps {
namespace {

void ExpectWellFormed(const TriangleMesh& mesh) {
  mesh.Validate();
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  ASSERT_EQ(mesh.uvs.size(), mesh.positions.size());
  for (const Vec3f& n : mesh.normals) EXPECT_NEAR(n.norm(), 1.f, 1e-4f);
  for (const Vec2f& uv : mesh.uvs) EXPECT_TRUE(uv.allFinite());
  const MeshTopology topo = AnalyzeTopology(mesh);
  EXPECT_EQ(topo.num_boundary_edges, 0u);
  EXPECT_EQ(topo.num_nonmanifold_edges, 0u);
  EXPECT_EQ(topo.num_inconsistent_edges, 0u);
  EXPECT_EQ(topo.num_degenerate_triangles, 0u);
  EXPECT_EQ(topo.num_closed_components, topo.num_components);
  EXPECT_NEAR(mesh.Bounds().min().z(), 0.0, 1e-6);
}

TEST(MakeVase, IsAClosedSurfaceOfRevolutionOfPaperSize) {
  const TriangleMesh vase = MakeVase();
  ExpectWellFormed(vase);
  EXPECT_NEAR(double(vase.num_triangles()), 7000.0, 500.0);
  const Vec3d size = vase.Bounds().sizes();
  EXPECT_NEAR(size.x(), 0.12, 0.015);
  EXPECT_NEAR(size.y(), 0.12, 0.015);
  EXPECT_NEAR(size.z(), 0.35, 1e-6);
  EXPECT_EQ(AnalyzeTopology(vase).num_components, 1u);
  for (const Vec2f& uv : vase.uvs) {
    EXPECT_GE(uv.x(), 0.f);
    EXPECT_LE(uv.x(), 1.f);
    EXPECT_GE(uv.y(), 0.f);
    EXPECT_LE(uv.y(), 1.f);
  }
}

TEST(MakePalace, HasPaperSizeCountAndSeveralMaterials) {
  const TriangleMesh palace = MakePalace();
  ExpectWellFormed(palace);
  EXPECT_NEAR(double(palace.num_triangles()), 21000.0, 2000.0);
  const Vec3d size = palace.Bounds().sizes();
  EXPECT_NEAR(size.x(), 0.70, 1e-6);
  EXPECT_NEAR(size.y(), 0.70, 1e-6);
  EXPECT_NEAR(size.z(), 0.35, 0.03);
  EXPECT_GE(palace.material_names.size(), 5u);
  for (size_t m = 0; m < palace.material_names.size(); ++m) {
    EXPECT_GT(std::count(palace.material_ids.begin(), palace.material_ids.end(), int(m)), 0)
        << palace.material_names[m];
  }
}

TEST(MakeWallOccluder, IsAWallWithABoxInFront) {
  const TriangleMesh scene = MakeWallOccluder();
  ExpectWellFormed(scene);
  EXPECT_EQ(AnalyzeTopology(scene).num_components, 2u);
  EXPECT_EQ(scene.material_names.size(), 2u);
}

TEST(MakeBuiltinObject, IsDeterministicAndKnowsItsNames) {
  for (const std::string& name : BuiltinObjectNames()) {
    const auto a = MakeBuiltinObject(name), b = MakeBuiltinObject(name);
    ASSERT_TRUE(a.has_value());
    EXPECT_EQ(a->positions, b->positions);
    EXPECT_EQ(a->triangles, b->triangles);
  }
  EXPECT_FALSE(MakeBuiltinObject("teapot").has_value());
}

}  // namespace
}  // namespace shaderlamps
