#include "shaderlamps/geometry/mesh_repair.h"

#include <gtest/gtest.h>

#include "shaderlamps/geometry/builtin_objects.h"
#include "shaderlamps/geometry/mesh_io.h"

namespace shaderlamps {
namespace {

// A unit tetrahedron with every corner stored separately (as STL does).
TriangleMesh Tetrahedron() {
  const Vec3f p[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  TriangleMesh mesh;
  mesh.material_names = {"default"};
  for (const auto& f : faces) {
    const int base = static_cast<int>(mesh.positions.size());
    for (int k = 0; k < 3; ++k) mesh.positions.push_back(p[f[k]]);
    mesh.triangles.emplace_back(base, base + 1, base + 2);
    mesh.material_ids.push_back(0);
  }
  return mesh;
}

TEST(AnalyzeTopology, ClosedTetrahedronWeldsUnsharedCorners) {
  const MeshTopology topo = AnalyzeTopology(Tetrahedron());
  EXPECT_EQ(topo.num_vertices, 12u);
  EXPECT_EQ(topo.num_welded_vertices, 4u);
  EXPECT_EQ(topo.num_edges, 6u);
  EXPECT_EQ(topo.num_boundary_edges, 0u);
  EXPECT_EQ(topo.num_inconsistent_edges, 0u);
  EXPECT_EQ(topo.num_inconsistent_manifold_edges, 0u);
  EXPECT_EQ(topo.num_closed_components, 1u);
}

TEST(RepairMesh, FlipsInconsistentFacesAndTurnsClosedPiecesOutward) {
  TriangleMesh mesh = Tetrahedron();
  std::swap(mesh.triangles[1][1], mesh.triangles[1][2]);  // one face inconsistent
  EXPECT_EQ(AnalyzeTopology(mesh).num_inconsistent_edges, 3u);
  MeshRepairReport report = RepairMesh(&mesh);
  EXPECT_EQ(report.after.num_inconsistent_edges, 0u);
  EXPECT_EQ(report.reoriented_edges, 3u);
  EXPECT_EQ(report.flipped_triangles, 1u);

  // All faces inward: the whole piece is turned outward.
  TriangleMesh inward = Tetrahedron();
  for (Vec3i& t : inward.triangles) std::swap(t[1], t[2]);
  report = RepairMesh(&inward);
  EXPECT_EQ(report.flipped_triangles, 4u);
  EXPECT_EQ(report.closed_components_turned_outward, 1u);
  // Outward: each face normal points away from the centroid.
  const Vec3f centroid(0.25f, 0.25f, 0.25f);
  for (size_t t = 0; t < inward.num_triangles(); ++t) {
    EXPECT_GT(inward.FaceNormal(t).dot(inward.positions[inward.triangles[t][0]] - centroid), 0);
  }
}

// Closed and outward: the tetrahedron and the built-in objects (each piece its own closed
// shell); not with a face missing (a boundary), one face flipped (inconsistent), every face
// flipped (inward), or an outward piece next to an inward one (each piece is checked).
TEST(IsClosedAndOutward, NeedsEveryPieceClosedConsistentAndOutward) {
  EXPECT_TRUE(IsClosedAndOutward(Tetrahedron()));
  for (const char* name : {"vase", "palace", "wall_occluder"}) EXPECT_TRUE(IsClosedAndOutward(*MakeBuiltinObject(name))) << name;
  EXPECT_FALSE(IsClosedAndOutward(TriangleMesh()));
  TriangleMesh open = Tetrahedron();
  open.triangles.pop_back();
  open.material_ids.pop_back();
  EXPECT_FALSE(IsClosedAndOutward(open));
  TriangleMesh one_flipped = Tetrahedron();
  std::swap(one_flipped.triangles[1][1], one_flipped.triangles[1][2]);
  EXPECT_FALSE(IsClosedAndOutward(one_flipped));
  TriangleMesh inward = Tetrahedron();
  for (Vec3i& t : inward.triangles) std::swap(t[1], t[2]);
  EXPECT_FALSE(IsClosedAndOutward(inward));
  TriangleMesh two = Tetrahedron();
  const TriangleMesh other = inward;
  for (const Vec3i& t : other.triangles) {
    const int base = static_cast<int>(two.positions.size());
    for (int k = 0; k < 3; ++k) two.positions.push_back(other.positions[t[k]] + Vec3f(3, 0, 0));
    two.triangles.emplace_back(base, base + 1, base + 2);
    two.material_ids.push_back(0);
  }
  EXPECT_FALSE(IsClosedAndOutward(two));
  RepairMesh(&two);
  EXPECT_TRUE(IsClosedAndOutward(two));
}

// Asked for inward closed pieces (a room seen from inside), an outward tetrahedron is turned
// inward, face by face (each face normal towards the centroid), and an inward one is kept.
TEST(RepairMesh, TurnsClosedPiecesInwardWhenAsked) {
  TriangleMesh mesh = Tetrahedron();
  MeshRepairReport report = RepairMesh(&mesh, {.closed_pieces_inward = true});
  EXPECT_EQ(report.closed_components_turned_inward, 1u);
  EXPECT_EQ(report.closed_components_turned_outward, 0u);
  EXPECT_EQ(report.flipped_triangles, 4u);
  const Vec3f centroid(0.25f, 0.25f, 0.25f);
  for (size_t t = 0; t < mesh.num_triangles(); ++t) {
    EXPECT_LT(mesh.FaceNormal(t).dot(mesh.positions[mesh.triangles[t][0]] - centroid), 0);
  }
  EXPECT_FALSE(IsClosedAndOutward(mesh));
  report = RepairMesh(&mesh, {.closed_pieces_inward = true});
  EXPECT_EQ(report.flipped_triangles, 0u);
}

TEST(RepairMesh, RemovesDegenerateTrianglesWithoutNaNNormals) {
  TriangleMesh mesh = Tetrahedron();
  mesh.positions.push_back({2, 2, 2});
  mesh.positions.push_back({2, 2, 2});
  mesh.positions.push_back({3, 3, 3});
  mesh.triangles.emplace_back(12, 13, 14);
  mesh.material_ids.push_back(0);
  const MeshRepairReport report = RepairMesh(&mesh);
  EXPECT_EQ(report.before.num_degenerate_triangles, 1u);
  EXPECT_EQ(report.removed_degenerate_triangles, 1u);
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  for (const Vec3f& n : mesh.normals) {
    EXPECT_TRUE(n.allFinite());
    EXPECT_NEAR(n.norm(), 1.0f, 1e-5f);
  }
}

TEST(ComputeVertexNormals, SplitsAtCreasesAndSmoothsBelowThem) {
  TriangleMesh mesh = Tetrahedron();
  ComputeVertexNormals(&mesh, 30.0);  // tetrahedron dihedral angles are sharp: flat faces
  for (size_t t = 0; t < mesh.num_triangles(); ++t) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_GT(mesh.normals[mesh.triangles[t][k]].dot(mesh.FaceNormal(t)), 0.9999f);
    }
  }
  TriangleMesh smooth = Tetrahedron();
  ComputeVertexNormals(&smooth, 179.0);
  // One normal per position: the corners at a position agree, pointing away from the solid.
  for (size_t i = 0; i < smooth.num_vertices(); ++i) {
    for (size_t j = 0; j < smooth.num_vertices(); ++j) {
      if (smooth.positions[i] == smooth.positions[j]) {
        EXPECT_GT(smooth.normals[i].dot(smooth.normals[j]), 0.9999f);
      }
    }
  }
}

TEST(RealBrokenMesh, TajMahalLoadsAndIsMadeConsistent) {
  const std::string path = std::string(SL_SHARED_DATA_DIR) + "/taj/tajmahal.stl";
  TriangleMesh mesh = ImportMesh(path, {.unit_scale = 0.001});
  EXPECT_EQ(mesh.num_triangles(), 5330u);
  const Box3d bounds = mesh.Bounds();
  EXPECT_NEAR(bounds.sizes().x(), 0.141, 0.002);
  EXPECT_NEAR(bounds.sizes().y(), 0.142, 0.002);
  EXPECT_NEAR(bounds.sizes().z(), 0.098, 0.002);
  const MeshTopology before = AnalyzeTopology(mesh);
  // Published counts for this file (shared/data/README.md).
  EXPECT_EQ(before.num_boundary_edges, 292u);
  EXPECT_EQ(before.num_nonmanifold_edges, 322u);
  EXPECT_EQ(before.num_inconsistent_edges, 472u);
  const MeshRepairReport report = RepairMesh(&mesh);
  EXPECT_EQ(before.num_inconsistent_manifold_edges, 101u);
  // What remains is the unavoidable part at edges shared by 3 or 4 faces, and the manifold
  // edges of pieces that cannot be oriented.
  EXPECT_LT(report.after.num_inconsistent_edges, before.num_inconsistent_edges);
  EXPECT_LE(report.after.num_inconsistent_manifold_edges, 5u);
  EXPECT_GT(report.flipped_triangles, 0u);
  EXPECT_EQ(report.after.num_degenerate_triangles, 0u);
  for (const Vec3f& n : mesh.normals) ASSERT_TRUE(n.allFinite());
}

}  // namespace
}  // namespace shaderlamps
