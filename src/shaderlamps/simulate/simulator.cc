#include "shaderlamps/simulate/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "shaderlamps/core/check.h"
#include "shaderlamps/core/parallel.h"

namespace shaderlamps {
namespace {

constexpr float kRayEpsilon = 1e-5f;  // metres: shadow and bounce rays start this far off the surface

// SplitMix64: a small, good, reproducible generator for per-pixel streams.
uint64_t NextRandom(uint64_t* state) {
  uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double Uniform(uint64_t* state) { return double(NextRandom(state) >> 11) * (1.0 / 9007199254740992.0); }

// Cosine-weighted direction about `normal`.
Vec3d SampleCosine(const Vec3d& normal, uint64_t* state) {
  const double u1 = Uniform(state), u2 = Uniform(state);
  const double r = std::sqrt(u1), phi = 2 * kPi * u2;
  const Vec3d a = std::abs(normal.x()) > 0.9 ? Vec3d::UnitY() : Vec3d::UnitX();
  const Vec3d t = normal.cross(a).normalized(), b = normal.cross(t);
  return (r * std::cos(phi) * t + r * std::sin(phi) * b + std::sqrt(std::max(0.0, 1 - u1)) * normal).normalized();
}

struct Hit {
  bool hit = false;
  Vec3d point, normal;  // normal faces the incoming ray (surfaces are two-sided)
  int mesh = -1, triangle = -1;
  float u = 0, v = 0;
  double t = std::numeric_limits<double>::infinity();
};

Hit Trace(const RayCaster& caster, const Vec3d& origin, const Vec3d& direction) {
  Ray ray;
  ray.origin = origin.cast<float>();
  ray.direction = direction.cast<float>();
  const RayHit h = caster.Intersect(ray);
  Hit hit;
  if (!h.hit) return hit;
  hit.hit = true;
  hit.t = h.t;
  hit.mesh = h.mesh_id;
  hit.triangle = h.triangle;
  hit.u = h.u;
  hit.v = h.v;
  // The point from the barycentrics, in double, so that it lies on the triangle.
  const TriangleMesh& mesh = caster.mesh(h.mesh_id);
  const Vec3i& tri = mesh.triangles[h.triangle];
  hit.point = (1.0 - h.u - h.v) * mesh.positions[tri[0]].cast<double>() + double(h.u) * mesh.positions[tri[1]].cast<double>() +
              double(h.v) * mesh.positions[tri[2]].cast<double>();
  hit.normal = h.normal.cast<double>();
  if (hit.normal.dot(direction) > 0) hit.normal = -hit.normal;
  return hit;
}

// k_u at a hit, per channel: the reflectance texture at the hit's UV (bilinear, repeating)
// or the mesh's constant.
Vec3d ReflectanceAt(const SimulationScene& scene, const Hit& hit) {
  const double constant = scene.reflectance[hit.mesh];
  if (size_t(hit.mesh) >= scene.reflectance_textures.size() || !scene.reflectance_textures[hit.mesh]) {
    return Vec3d::Constant(constant);
  }
  const TriangleMesh& mesh = scene.caster->mesh(hit.mesh);
  if (!mesh.has_uvs()) return Vec3d::Constant(constant);
  const Vec3i& tri = mesh.triangles[hit.triangle];
  const Vec2f uv = (1 - hit.u - hit.v) * mesh.uvs[tri[0]] + hit.u * mesh.uvs[tri[1]] + hit.v * mesh.uvs[tri[2]];
  ResolvedMaterial texture;
  texture.material.albedo = Vec3d::Ones();
  texture.texture = scene.reflectance_textures[hit.mesh];
  return AlbedoAt(texture, uv.cast<double>());
}

bool Occluded(const RayCaster& caster, const Vec3d& from, const Vec3d& normal, const Vec3d& to) {
  Ray ray;
  ray.origin = (from + double(kRayEpsilon) * normal).cast<float>();
  const Vec3d d = to - from;
  ray.direction = d.cast<float>();
  ray.t_far = 1.0f - 1e-5f;
  return caster.Occluded(ray);
}

// Direct irradiance from the true projectors; `lit` is set when some projector sends more
// than its black level here.
Vec3d DirectIrradiance(const SimulationScene& scene, const std::vector<TrueProjector>& projectors, const Vec3d& point,
                       const Vec3d& normal, bool* lit) {
  Vec3d e = Vec3d::Zero();
  for (const TrueProjector& p : projectors) {
    const Vec3d centre = p.proj_from_world.InverseOrigin();
    const Vec3d to_centre = centre - point;
    const double distance = to_centre.norm();
    const double cos_theta = normal.dot(to_centre) / distance;
    if (cos_theta <= 0) continue;
    const Vec3d in_proj = p.proj_from_world * point;
    if (!(in_proj.z() > 0)) continue;
    const auto pixel = p.camera.Project(in_proj);
    if (!pixel || !p.camera.InImage(*pixel)) continue;
    if (Occluded(*scene.caster, point, normal, centre)) continue;
    // Each projector pixel is a small square of light: the pixel that holds the projection.
    const int x = static_cast<int>(pixel->x()), y = static_cast<int>(pixel->y());
    Vec3d drive = Vec3d::Zero();
    if (p.frame != nullptr) {
      for (int c = 0; c < 3; ++c) drive[c] = p.frame->at(x, y, std::min(c, p.frame->channels() - 1)) / 65535.0;
    }
    Vec3d irradiance = IrradianceFromDrive(drive, distance, cos_theta, p.response);
    if (p.vignetting > 0) irradiance *= std::pow(in_proj.z() / in_proj.norm(), p.vignetting);
    e += irradiance;
    if (lit && drive.maxCoeff() > 0) *lit = true;
  }
  return e;
}

}  // namespace

namespace {

// E_indirect = pi * E[L_in] over cosine-weighted directions, L_in = k_u / pi * E(y), with
// one path per sample beyond the first bounce.
Vec3d IndirectIrradiance(const SimulationScene& scene, const std::vector<TrueProjector>& projectors,
                         const Vec3d& point, const Vec3d& normal, int bounces, int samples,
                         const Vec3d& ambient_irradiance, uint64_t* rng_state) {
  if (bounces <= 0 || samples <= 0) return Vec3d::Zero();
  Vec3d indirect = Vec3d::Zero();
  for (int s = 0; s < samples; ++s) {
    const Vec3d direction = SampleCosine(normal, rng_state);
    const Hit hit = Trace(*scene.caster, point + double(kRayEpsilon) * normal, direction);
    if (!hit.hit) continue;
    const Vec3d e = DirectIrradiance(scene, projectors, hit.point, hit.normal, nullptr) + ambient_irradiance +
                    IndirectIrradiance(scene, projectors, hit.point, hit.normal, bounces - 1, 1, ambient_irradiance, rng_state);
    indirect += ReflectanceAt(scene, hit).cwiseProduct(e);
  }
  return indirect / samples;
}

}  // namespace

Vec3d IrradianceAt(const SimulationScene& scene, const std::vector<TrueProjector>& projectors, const Vec3d& point,
                   const Vec3d& normal, int bounces, int samples, const Vec3d& ambient_irradiance, uint64_t* rng_state) {
  return DirectIrradiance(scene, projectors, point, normal, nullptr) + ambient_irradiance +
         IndirectIrradiance(scene, projectors, point, normal, bounces, samples, ambient_irradiance, rng_state);
}

SimulationResult SimulatePerceived(const SimulationScene& scene, const std::vector<TrueProjector>& projectors,
                                   const SimulatedCamera& viewer, const SimulationOptions& options) {
  SL_CHECK(scene.caster != nullptr);
  for (const TrueProjector& p : projectors) {
    SL_CHECK_MSG(p.frame == nullptr || (p.frame->width() == p.camera.width && p.frame->height() == p.camera.height),
                 "projector '{}': frame {}x{} for a {}x{} projector", p.name, p.frame->width(), p.frame->height(),
                 p.camera.width, p.camera.height);
  }
  const int w = viewer.camera.width, h = viewer.camera.height, k = std::max(1, options.supersampling);
  SimulationResult result;
  result.image = ImageF(w, h, 3, 0.f);
  result.object_mask = Image8(w, h, 1, 0);
  result.lit_mask = Image8(w, h, 1, 0);
  result.depth = ImageF(w, h, 1, std::numeric_limits<float>::infinity());
  const Rigid3d world_from_cam = viewer.cam_from_world.Inverse();
  const Vec3d eye = world_from_cam.translation;
  ParallelFor(size_t(w) * h, options.num_threads, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
      uint64_t rng = options.seed * 0x9E3779B97F4A7C15ull + i;
      Vec3d sum = Vec3d::Zero();
      bool object = false, lit = false;
      for (int sy = 0; sy < k; ++sy) {
        for (int sx = 0; sx < k; ++sx) {
          const Vec2d pixel(x + (sx + 0.5) / k, y + (sy + 0.5) / k);
          const Vec3d direction = (world_from_cam.rotation * viewer.camera.Unproject(pixel)).normalized();
          const Hit hit = Trace(*scene.caster, eye, direction);
          if (!hit.hit) continue;
          if (sx == k / 2 && sy == k / 2) result.depth.at(x, y) = static_cast<float>(hit.t);
          object = true;
          const Vec3d e = DirectIrradiance(scene, projectors, hit.point, hit.normal, &lit) + options.ambient_irradiance +
                          IndirectIrradiance(scene, projectors, hit.point, hit.normal, options.bounces,
                                             options.samples_per_pixel, options.ambient_irradiance, &rng);
          sum += ReflectanceAt(scene, hit).cwiseProduct(e) / kPi;
        }
      }
      const Vec3d radiance = viewer.exposure * sum / double(k * k);
      for (int c = 0; c < 3; ++c) result.image.at(x, y, c) = static_cast<float>(radiance[c]);
      result.object_mask.at(x, y) = object;
      result.lit_mask.at(x, y) = lit;
    }
  });
  return result;
}

ImageF RenderTarget(const SimulationScene& scene, const ResolvedAppearance& appearance, const SimulatedCamera& viewer,
                    const TargetOptions& options) {
  const int w = viewer.camera.width, h = viewer.camera.height, k = std::max(1, options.supersampling);
  ImageF image(w, h, 3, 0.f);
  const Rigid3d world_from_cam = viewer.cam_from_world.Inverse();
  const Vec3d eye = world_from_cam.translation;
  ParallelFor(size_t(w) * h, options.num_threads, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
      Vec3d sum = Vec3d::Zero();
      for (int sy = 0; sy < k; ++sy) {
        for (int sx = 0; sx < k; ++sx) {
          const Vec2d pixel(x + (sx + 0.5) / k, y + (sy + 0.5) / k);
          const Vec3d direction = (world_from_cam.rotation * viewer.camera.Unproject(pixel)).normalized();
          const Hit hit = Trace(*scene.caster, eye, direction);
          if (!hit.hit) continue;
          const TriangleMesh& mesh = scene.caster->mesh(hit.mesh);
          const ResolvedMaterial& material = appearance.materials[hit.mesh][mesh.material_ids[hit.triangle]];
          SurfaceMaterial surface = material.material;
          if (mesh.has_uvs()) {
            const Vec3i& tri = mesh.triangles[hit.triangle];
            const Vec2f uv = (1 - hit.u - hit.v) * mesh.uvs[tri[0]] + hit.u * mesh.uvs[tri[1]] + hit.v * mesh.uvs[tri[2]];
            surface.albedo = AlbedoAt(material, uv.cast<double>());
          }
          std::vector<LightAtPoint> lights;
          for (const VirtualLight& light : appearance.lights) {
            double visibility = 1.0;
            if (light.shadows) {
              const Vec3d to =
                  light.IsPositional() ? light.position : hit.point - 1e3 * light.direction.normalized();
              visibility = Occluded(*scene.caster, hit.point, hit.normal, to) ? 0.0 : 1.0;
            }
            lights.push_back(EvaluateLight(light, hit.point, visibility));
          }
          sum += ShadeVirtual(hit.point, hit.normal, eye, surface, lights, appearance.ambient);
        }
      }
      const Vec3d radiance = viewer.exposure * options.brightness * sum / double(k * k);
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = static_cast<float>(radiance[c]);
    }
  });
  return image;
}

}  // namespace shaderlamps
