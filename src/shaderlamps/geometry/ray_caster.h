// Ray casting against triangle meshes with Embree 3 (closest hit and occlusion, single and
// batched, multithreaded). Embree stays inside ray_caster.cc. Each added mesh is one
// geometry; hits report which mesh, which triangle and the barycentrics (u, v) so that the
// hit point is (1-u-v) p0 + u p1 + v p2.
#pragma once

#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "shaderlamps/geometry/triangle_mesh.h"

namespace shaderlamps {

struct Ray {
  Vec3f origin = Vec3f::Zero();
  Vec3f direction = Vec3f::UnitZ();  // need not be unit length; t is in its units
  float t_near = 0.f;
  float t_far = std::numeric_limits<float>::infinity();
};

struct RayHit {
  bool hit = false;
  float t = std::numeric_limits<float>::infinity();
  int mesh_id = -1;
  int triangle = -1;
  float u = 0, v = 0;
  Vec3f geometric_normal = Vec3f::Zero();  // unit, (p1 - p0) x (p2 - p0) of the triangle
  // Unit surface normal: the mesh's vertex normals interpolated at (u, v) where it has them
  // (smooth across the facets of a curved surface, sharp at creases), else geometric_normal.
  Vec3f normal = Vec3f::Zero();
};

class RayCaster {
 public:
  RayCaster();
  ~RayCaster();
  RayCaster(RayCaster&&) noexcept;
  RayCaster& operator=(RayCaster&&) noexcept;
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // Adds a mesh (copied into Embree's buffers) and returns its id (0, 1, ...). The scene
  // must be committed again before the next query.
  int AddMesh(const TriangleMesh& mesh);
  void Commit();

  // Precondition: the ray's origin and direction components within +-1.8e18 (Embree's
  // limit, its traversal asserts it) and t_near, t_far not NaN; CheckError otherwise.
  RayHit Intersect(const Ray& ray) const;
  bool Occluded(const Ray& ray) const;

  // Batched queries, split over `num_threads` threads (0 = hardware concurrency).
  void IntersectBatch(std::span<const Ray> rays, std::span<RayHit> hits, int num_threads = 0) const;
  void OccludedBatch(std::span<const Ray> rays, std::span<char> occluded, int num_threads = 0) const;

  const TriangleMesh& mesh(int id) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Whether `point` lies outside the solids of `caster`'s meshes, each of which must be closed
// and outward (mesh_repair.h's IsClosedAndOutward): along each of three fixed directions the
// first surface met faces the point (the ray enters a solid there), or none is met. A hit
// closer than `min_distance` (the point on a surface) or on a face seen edge-on counts as
// inside, so a true answer is certain.
bool IsOutsideSolids(const RayCaster& caster, const Vec3d& point, double min_distance = 1e-6);

}  // namespace shaderlamps
