#include "shaderlamps/blending/coverage.h"

#include <cmath>
#include <limits>

#include "shaderlamps/core/parallel.h"

namespace shaderlamps {

size_t Coverage::NumLit() const {
  size_t n = 0;
  for (uint8_t l : lit) n += l;
  return n;
}

Coverage ComputeCoverageRayCast(const RayCaster& scene, const PinholeCamera& camera,
                                const Rigid3d& proj_from_world, const CoverageOptions& options) {
  Coverage coverage;
  coverage.width = camera.width;
  coverage.height = camera.height;
  const size_t n = size_t(camera.width) * camera.height;
  coverage.point_in_world.assign(n, Vec3f::Zero());
  coverage.normal_in_world.assign(n, Vec3f::Zero());
  coverage.depth.assign(n, std::numeric_limits<float>::infinity());
  coverage.object_id.assign(n, -1);
  coverage.triangle.assign(n, -1);
  coverage.material_id.assign(n, -1);
  coverage.uv.assign(n, Vec2f::Zero());
  coverage.cos_theta.assign(n, 0.f);
  coverage.lit.assign(n, 0);
  const Rigid3d world_from_proj = proj_from_world.Inverse();
  const Mat3d rotation = world_from_proj.RotationMatrix();
  const Vec3d centre = world_from_proj.translation;
  const Mat3d proj_rotation = proj_from_world.RotationMatrix();
  const double cos_max = std::cos(options.theta_max_deg * M_PI / 180.0);
  ParallelFor(n, options.num_threads, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const int x = static_cast<int>(i % camera.width), y = static_cast<int>(i / camera.width);
      Ray ray;
      ray.origin = centre.cast<float>();
      ray.direction = (rotation * camera.Unproject(Vec2d(x + 0.5, y + 0.5))).normalized().cast<float>();
      const RayHit hit = scene.Intersect(ray);
      if (!hit.hit) continue;
      // The hit point from the barycentrics, in double, so that it lies on the triangle.
      const TriangleMesh& mesh = scene.mesh(hit.mesh_id);
      const Vec3i& tri = mesh.triangles[hit.triangle];
      const Vec3d point = (1.0 - hit.u - hit.v) * mesh.positions[tri[0]].cast<double>() +
                          double(hit.u) * mesh.positions[tri[1]].cast<double>() +
                          double(hit.v) * mesh.positions[tri[2]].cast<double>();
      const Vec3d normal = hit.normal.cast<double>();  // the physical normal
      const Vec3d to_projector = (centre - point).normalized();
      double cos_theta = normal.dot(to_projector);
      coverage.point_in_world[i] = point.cast<float>();
      coverage.depth[i] = static_cast<float>((proj_rotation * point + proj_from_world.translation).z());
      coverage.object_id[i] = hit.mesh_id;
      coverage.triangle[i] = hit.triangle;
      coverage.material_id[i] = mesh.material_ids[hit.triangle];
      if (mesh.has_uvs()) {
        coverage.uv[i] = (1 - hit.u - hit.v) * mesh.uvs[tri[0]] + hit.u * mesh.uvs[tri[1]] + hit.v * mesh.uvs[tri[2]];
      }
      // A back face (open mesh seen from inside) is hit but not lit.
      coverage.normal_in_world[i] = normal.cast<float>();
      coverage.cos_theta[i] = static_cast<float>(cos_theta);
      coverage.lit[i] = cos_theta >= cos_max ? 1 : 0;
    }
  });
  return coverage;
}

}  // namespace shaderlamps
