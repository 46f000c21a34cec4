#include "shaderlamps/geometry/ray_caster.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>

#include "shaderlamps/core/check.h"
#include "shaderlamps/core/parallel.h"

namespace shaderlamps {

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<TriangleMesh> meshes;
  bool committed = false;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayCaster::RayCaster() : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice(nullptr);
  SL_CHECK_MSG(impl_->device != nullptr, "Embree device creation failed (error {})",
               static_cast<int>(rtcGetDeviceError(nullptr)));
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
}

RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;

int RayCaster::AddMesh(const TriangleMesh& mesh) {
  mesh.Validate();
  RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
      std::max<size_t>(mesh.num_vertices(), 1)));
  for (size_t i = 0; i < mesh.num_vertices(); ++i) {
    for (int k = 0; k < 3; ++k) vertices[3 * i + k] = mesh.positions[i][k];
  }
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
      mesh.num_triangles()));
  for (size_t i = 0; i < mesh.num_triangles(); ++i) {
    for (int k = 0; k < 3; ++k) indices[3 * i + k] = static_cast<unsigned>(mesh.triangles[i][k]);
  }
  rtcCommitGeometry(geometry);
  const unsigned id = rtcAttachGeometry(impl_->scene, geometry);
  rtcReleaseGeometry(geometry);
  SL_CHECK_EQ(id, impl_->meshes.size());
  impl_->meshes.push_back(mesh);
  impl_->committed = false;
  return static_cast<int>(id);
}

void RayCaster::Commit() {
  rtcCommitScene(impl_->scene);
  impl_->committed = true;
}

const TriangleMesh& RayCaster::mesh(int id) const { return impl_->meshes.at(id); }

namespace {
// Embree's own test of a ray it may trace (RayK<1>::valid(), an assertion in its traversal):
// origin and direction components within +-FLT_LARGE, t_near and t_far not NaN.
bool IsTraceable(const Ray& ray) {
  constexpr float kLarge = 1.844e18f;  // Embree's FLT_LARGE
  return (ray.origin.array().abs() <= kLarge).all() && (ray.direction.array().abs() <= kLarge).all() &&
         !std::isnan(ray.t_near) && !std::isnan(ray.t_far);
}

void FillRay(const Ray& ray, RTCRay* r) {
  SL_CHECK_MSG(IsTraceable(ray), "RayCaster: a ray with a non-finite or huge origin or direction");
  r->org_x = ray.origin.x();
  r->org_y = ray.origin.y();
  r->org_z = ray.origin.z();
  r->dir_x = ray.direction.x();
  r->dir_y = ray.direction.y();
  r->dir_z = ray.direction.z();
  r->tnear = ray.t_near;
  r->tfar = ray.t_far;
  r->time = 0;
  r->mask = 0xFFFFFFFF;
  r->id = 0;
  r->flags = 0;
}
}  // namespace

RayHit RayCaster::Intersect(const Ray& ray) const {
  SL_CHECK_MSG(impl_->committed, "RayCaster::Commit() must be called before queries");
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rayhit;
  FillRay(ray, &rayhit.ray);
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rayhit);
  RayHit hit;
  if (rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
  hit.hit = true;
  hit.t = rayhit.ray.tfar;
  hit.mesh_id = static_cast<int>(rayhit.hit.geomID);
  hit.triangle = static_cast<int>(rayhit.hit.primID);
  hit.u = rayhit.hit.u;
  hit.v = rayhit.hit.v;
  const TriangleMesh& mesh = impl_->meshes[hit.mesh_id];
  hit.geometric_normal = mesh.FaceNormal(hit.triangle);
  hit.normal = hit.geometric_normal;
  if (mesh.has_normals()) {
    const Vec3i& tri = mesh.triangles[hit.triangle];
    const Vec3f smooth = (1 - hit.u - hit.v) * mesh.normals[tri[0]] + hit.u * mesh.normals[tri[1]] +
                         hit.v * mesh.normals[tri[2]];
    // A vertex normal that disagrees with its face (a folded or repaired mesh) is not used.
    if (smooth.norm() > 1e-6f && smooth.dot(hit.geometric_normal) > 0) hit.normal = smooth.normalized();
  }
  return hit;
}

bool RayCaster::Occluded(const Ray& ray) const {
  SL_CHECK_MSG(impl_->committed, "RayCaster::Commit() must be called before queries");
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r;
  FillRay(ray, &r);
  rtcOccluded1(impl_->scene, &context, &r);
  return r.tfar < 0;  // Embree sets tfar = -inf on a hit
}

void RayCaster::IntersectBatch(std::span<const Ray> rays, std::span<RayHit> hits,
                               int num_threads) const {
  SL_CHECK_EQ(rays.size(), hits.size());
  ParallelFor(rays.size(), num_threads, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) hits[i] = Intersect(rays[i]);
  });
}

void RayCaster::OccludedBatch(std::span<const Ray> rays, std::span<char> occluded,
                              int num_threads) const {
  SL_CHECK_EQ(rays.size(), occluded.size());
  ParallelFor(rays.size(), num_threads, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) occluded[i] = Occluded(rays[i]) ? 1 : 0;
  });
}

bool IsOutsideSolids(const RayCaster& caster, const Vec3d& point, double min_distance) {
  // Three directions far from the axes and from one another, so that a ray does not run along
  // the faces or edges of an axis-aligned model.
  const Vec3d directions[3] = {Vec3d(0.5773, 0.6124, 0.5400), Vec3d(-0.7071, 0.3162, -0.6325),
                               Vec3d(0.2673, -0.8018, -0.5345)};
  for (const Vec3d& direction : directions) {
    Ray ray;
    ray.origin = point.cast<float>();
    ray.direction = direction.normalized().cast<float>();
    const RayHit hit = caster.Intersect(ray);
    if (!hit.hit) continue;
    if (hit.t < min_distance) return false;
    if (hit.geometric_normal.dot(ray.direction) > -1e-4f) return false;  // leaves a solid, or edge-on
  }
  return true;
}

}  // namespace shaderlamps
