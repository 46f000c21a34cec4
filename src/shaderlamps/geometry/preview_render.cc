#include "shaderlamps/geometry/preview_render.h"

#include <algorithm>
#include <cmath>

#include "shaderlamps/core/parallel.h"
#include "shaderlamps/geometry/ray_caster.h"
#include "shaderlamps/image/texture_sampling.h"

namespace shaderlamps {

void FramePreviewCamera(const Box3d& bounds, int width, int height, PinholeCamera* camera,
                        Rigid3d* cam_from_world) {
  const Vec3d centre = bounds.center();
  const double radius = 0.5 * bounds.sizes().norm();
  const double fov = 35.0 * M_PI / 180.0;
  const double distance = radius / std::sin(0.5 * fov) * 1.05;
  const Vec3d direction = Vec3d(0.55, -0.75, 0.45).normalized();
  *cam_from_world = LookAt(centre + distance * direction, centre, Vec3d::UnitZ());
  camera->width = width;
  camera->height = height;
  camera->fx = camera->fy = 0.5 * std::min(width, height) / std::tan(0.5 * fov);
  camera->cx = 0.5 * width;
  camera->cy = 0.5 * height;
}

ImageF RenderPreview(const TriangleMesh& mesh, const PinholeCamera& camera,
                     const Rigid3d& cam_from_world, const std::map<std::string, ImageF>& textures,
                     const PreviewOptions& options) {
  RayCaster caster;
  caster.AddMesh(mesh);
  caster.Commit();
  const Rigid3d world_from_cam = cam_from_world.Inverse();
  const Vec3f origin = world_from_cam.translation.cast<float>();
  const Mat3d world_from_cam_rotation = world_from_cam.RotationMatrix();
  std::vector<const ImageF*> texture_of_material(mesh.material_names.size(), nullptr);
  for (size_t m = 0; m < mesh.material_names.size(); ++m) {
    auto it = textures.find(mesh.material_names[m]);
    if (it != textures.end()) texture_of_material[m] = &it->second;
  }
  const Vec3f key = (-options.key_light_direction.normalized()).cast<float>();
  ImageF image(camera.width, camera.height, 3);
  ParallelFor(size_t(camera.width) * camera.height, options.num_threads, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const int x = static_cast<int>(i % camera.width), y = static_cast<int>(i / camera.width);
      Ray ray;
      ray.origin = origin;
      ray.direction = (world_from_cam_rotation * camera.Unproject(Vec2d(x + 0.5, y + 0.5))).normalized().cast<float>();
      const RayHit hit = caster.Intersect(ray);
      Vec3f color = options.background.cast<float>();
      if (hit.hit) {
        const Vec3i& tri = mesh.triangles[hit.triangle];
        const float w0 = 1 - hit.u - hit.v;
        Vec3f normal = hit.normal;
        if (normal.dot(ray.direction) > 0) normal = -normal;
        Vec3f base(0.75f, 0.75f, 0.75f);
        const ImageF* texture = texture_of_material[mesh.material_ids[hit.triangle]];
        if (texture != nullptr && mesh.has_uvs()) {
          const Vec2f uv = w0 * mesh.uvs[tri[0]] + hit.u * mesh.uvs[tri[1]] + hit.v * mesh.uvs[tri[2]];
          const auto texel = SampleTextureBilinear(*texture, uv.x(), uv.y());
          base = Vec3f(float(texel[0]), float(texel[1]), float(texel[2]));
        }
        const float lambert = std::max(0.f, normal.dot(key));
        const float head = std::max(0.f, -normal.dot(ray.direction));
        color = base * (0.75f * lambert + 0.3f * head + 0.05f);
      }
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = color[c];
    }
  });
  return image;
}

}  // namespace shaderlamps
