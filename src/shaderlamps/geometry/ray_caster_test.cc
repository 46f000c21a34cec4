#include "shaderlamps/geometry/ray_caster.h"

#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "shaderlamps/core/check.h"
#include "shaderlamps/geometry/builtin_objects.h"

namespace shaderlamps {
namespace {

// The wall and occluder, committed.
RayCaster WallCaster() {
  RayCaster caster;
  caster.AddMesh(MakeWallOccluder());
  caster.Commit();
  return caster;
}

// From 2 m in front of the wall (wall face at y = 0), beside the box, towards the wall.
Ray RayAtTheWall() {
  Ray ray;
  ray.origin = Vec3f(0.3f, -2.0f, 0.5f);
  ray.direction = Vec3f(0, 1, 0);
  return ray;
}

TEST(RayCaster, HitsTheWallAtTheClosedFormDistance) {
  const RayCaster caster = WallCaster();
  Ray ray = RayAtTheWall();
  const RayHit hit = caster.Intersect(ray);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.t, 2.0f, 1e-5f);
  EXPECT_NEAR(hit.geometric_normal.y(), -1.0f, 1e-6f);  // faces the ray
  // Through the box: it stops at the box front face, y = -0.4.
  ray.origin = Vec3f(0.0f, -2.0f, 0.1f);
  const RayHit box_hit = caster.Intersect(ray);
  ASSERT_TRUE(box_hit.hit);
  EXPECT_NEAR(box_hit.t, 1.6f, 1e-5f);
  EXPECT_TRUE(caster.Occluded(ray));
  ray.t_far = 1.5f;
  EXPECT_FALSE(caster.Occluded(ray));
}

// A ray Embree would assert on (its traversal aborts the process) is a CheckError instead: a
// NaN or huge origin or direction, a NaN t range. Rays within the limit still trace.
TEST(RayCaster, UntraceableRaysAreCheckErrors) {
  const RayCaster caster = WallCaster();
  const Ray ray = RayAtTheWall();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int field = 0; field < 5; ++field) {
    Ray bad = ray;
    if (field == 0) bad.origin.z() = nan;
    if (field == 1) bad.origin.x() = 1e20f;
    if (field == 2) bad.direction.y() = std::numeric_limits<float>::infinity();
    if (field == 3) bad.t_near = nan;
    if (field == 4) bad.t_far = nan;
    EXPECT_THROW(caster.Intersect(bad), CheckError) << field;
    EXPECT_THROW(caster.Occluded(bad), CheckError) << field;
  }
  Ray far = ray;
  far.origin.y() = -1.8e18f;
  EXPECT_NO_THROW(caster.Intersect(far));
  far.origin.y() = -1e6f;
  EXPECT_TRUE(caster.Intersect(far).hit);
}

// Points about the wall and occluder (two closed boxes: the wall slab and the box standing in
// front of it, each one material group) against the boxes' extents: outside where in neither;
// points on a face count as inside.
TEST(IsOutsideSolids, AgreesWithTheBoxesExtents) {
  const TriangleMesh mesh = MakeWallOccluder();
  RayCaster caster;
  caster.AddMesh(mesh);
  caster.Commit();
  std::vector<Box3d> boxes(mesh.material_names.size());
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) boxes[mesh.material_ids[i]].extend(mesh.positions[mesh.triangles[i][k]].cast<double>());
  }
  ASSERT_EQ(boxes.size(), 2u);
  Box3d around = mesh.Bounds();
  around.extend(around.min() - Vec3d::Constant(0.1));
  around.extend(around.max() + Vec3d::Constant(0.1));
  std::mt19937 rng(5);
  size_t inside = 0;
  for (int i = 0; i < 4000; ++i) {
    Vec3d p;
    for (int c = 0; c < 3; ++c) p[c] = std::uniform_real_distribution<double>(around.min()[c], around.max()[c])(rng);
    const bool in_a_box = boxes[0].contains(p) || boxes[1].contains(p);
    inside += in_a_box;
    EXPECT_EQ(IsOutsideSolids(caster, p), !in_a_box) << p.transpose();
  }
  EXPECT_GT(inside, 100u);
  EXPECT_FALSE(IsOutsideSolids(caster, boxes[1].center()));
  EXPECT_FALSE(IsOutsideSolids(caster, Vec3d(boxes[1].center().x(), boxes[1].min().y(), boxes[1].center().z())))
      << "on the box's front face";
  EXPECT_TRUE(IsOutsideSolids(caster, Vec3d(0, -2, 0.5)));
  RayCaster empty;
  empty.Commit();
  EXPECT_TRUE(IsOutsideSolids(empty, Vec3d::Zero())) << "no solids";
}

TEST(RayCaster, BatchedQueriesEqualSingleOnes) {
  RayCaster caster;
  caster.AddMesh(MakeVase());
  caster.Commit();
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<Ray> rays(5000);
  for (Ray& ray : rays) {
    ray.origin = Vec3f(0.5f * u(rng), -1.0f, 0.175f + 0.2f * u(rng));
    ray.direction = (Vec3f(0.05f * u(rng), 0, 0.175f + 0.2f * u(rng)) - ray.origin).normalized();
  }
  std::vector<RayHit> hits(rays.size());
  std::vector<char> occluded(rays.size());
  caster.IntersectBatch(rays, hits, 2);
  caster.OccludedBatch(rays, occluded, 2);
  int num_hits = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    const RayHit single = caster.Intersect(rays[i]);
    ASSERT_EQ(single.hit, hits[i].hit);
    ASSERT_EQ(bool(occluded[i]), single.hit);
    if (single.hit) {
      ++num_hits;
      EXPECT_EQ(single.triangle, hits[i].triangle);
      EXPECT_FLOAT_EQ(single.t, hits[i].t);
      // The hit point lies on the triangle's plane.
      const TriangleMesh& mesh = caster.mesh(0);
      const Vec3i& tri = mesh.triangles[single.triangle];
      const Vec3f p = rays[i].origin + single.t * rays[i].direction;
      const Vec3f q = (1 - single.u - single.v) * mesh.positions[tri[0]] +
                      single.u * mesh.positions[tri[1]] + single.v * mesh.positions[tri[2]];
      EXPECT_LT((p - q).norm(), 1e-5f);
    }
  }
  EXPECT_GT(num_hits, 100);
}

}  // namespace
}  // namespace shaderlamps
