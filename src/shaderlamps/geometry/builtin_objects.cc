#include "shaderlamps/geometry/builtin_objects.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "shaderlamps/geometry/mesh_repair.h"

namespace shaderlamps {
namespace {

constexpr double kPi = std::numbers::pi;

// Revolves a (radius, height) profile about the vertical axis through `center`. The profile
// runs so that the surface's outside is on its right when walking it with the axis on the
// left (bottom centre -> outward -> up), which winds triangles outward. Rings of radius 0
// become fans. v runs along the profile's arc length (0..v_scale).
void AppendRevolution(TriangleMesh* mesh, const std::vector<Vec2d>& profile, int segments,
                      const Vec3d& center, const std::string& material, double v_scale = 1.0) {
  const int material_id = mesh->MaterialIndex(material);
  const int base = static_cast<int>(mesh->positions.size());
  std::vector<double> arc(profile.size(), 0.0);
  for (size_t i = 1; i < profile.size(); ++i) arc[i] = arc[i - 1] + (profile[i] - profile[i - 1]).norm();
  const int ring = segments + 1;  // a seam column duplicates the first for UVs
  for (size_t i = 0; i < profile.size(); ++i) {
    for (int j = 0; j <= segments; ++j) {
      const double phi = 2 * kPi * (j % segments) / segments;
      const double r = profile[i].x();
      mesh->positions.emplace_back((center + Vec3d(r * std::cos(phi), r * std::sin(phi), profile[i].y())).cast<float>());
      mesh->uvs.emplace_back(float(double(j) / segments), float(v_scale * arc[i] / arc.back()));
    }
  }
  for (size_t i = 0; i + 1 < profile.size(); ++i) {
    for (int j = 0; j < segments; ++j) {
      const int a = base + int(i) * ring + j, b = a + 1;
      const int d = a + ring, c = d + 1;
      if (profile[i].x() > 0) {
        mesh->triangles.emplace_back(a, b, c);
        mesh->material_ids.push_back(material_id);
      }
      if (profile[i + 1].x() > 0) {
        mesh->triangles.emplace_back(a, c, d);
        mesh->material_ids.push_back(material_id);
      }
    }
  }
}

// An axis-aligned box, each face an n x n grid with planar UVs in units of `uv_size` metres.
void AppendBox(TriangleMesh* mesh, const Vec3d& lo, const Vec3d& hi, const std::string& material,
               int subdivisions = 1, double uv_size = 0.1) {
  const int material_id = mesh->MaterialIndex(material);
  const Vec3d size = hi - lo;
  // For each face: origin corner, two edge vectors (u, v) with u x v pointing outward.
  struct Face { Vec3d origin, u, v; };
  const Face faces[6] = {
      {lo, Vec3d(0, size.y(), 0), Vec3d(size.x(), 0, 0)},                          // -z
      {Vec3d(lo.x(), lo.y(), hi.z()), Vec3d(size.x(), 0, 0), Vec3d(0, size.y(), 0)},  // +z
      {lo, Vec3d(size.x(), 0, 0), Vec3d(0, 0, size.z())},                          // -y
      {Vec3d(hi.x(), hi.y(), lo.z()), Vec3d(-size.x(), 0, 0), Vec3d(0, 0, size.z())},  // +y
      {Vec3d(lo.x(), hi.y(), lo.z()), Vec3d(0, -size.y(), 0), Vec3d(0, 0, size.z())},  // -x
      {Vec3d(hi.x(), lo.y(), lo.z()), Vec3d(0, size.y(), 0), Vec3d(0, 0, size.z())},   // +x
  };
  const int n = subdivisions;
  for (const Face& face : faces) {
    const int base = static_cast<int>(mesh->positions.size());
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        const double s = double(j) / n, t = double(i) / n;
        mesh->positions.emplace_back((face.origin + s * face.u + t * face.v).cast<float>());
        mesh->uvs.emplace_back(float(s * face.u.norm() / uv_size), float(t * face.v.norm() / uv_size));
      }
    }
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const int a = base + i * (n + 1) + j, b = a + 1, d = a + n + 1, c = d + 1;
        mesh->triangles.emplace_back(a, b, c);
        mesh->triangles.emplace_back(a, c, d);
        mesh->material_ids.push_back(material_id);
        mesh->material_ids.push_back(material_id);
      }
    }
  }
}

// A pointed (equilateral) arch frame standing proud of a facade: a rectangular cross-section
// (width `band` in the facade plane, `depth` outward) swept along the arch's centre line.
// The facade point (s, h) maps to origin + s * along + h * up; `out` is the facade normal.
void AppendArch(TriangleMesh* mesh, const Vec3d& origin, const Vec3d& along, const Vec3d& out,
                double span, double spring_height, double band, double depth,
                const std::string& material, int steps_per_arc = 24) {
  const Vec3d up = Vec3d::UnitZ();
  // Centre line in facade coordinates, with unit normals pointing away from the opening.
  std::vector<Vec2d> centre, normal;
  const double half = span / 2;
  const int pier_steps = 4;
  for (int i = 0; i <= pier_steps; ++i) {  // left pier, bottom to springing
    centre.emplace_back(-half, spring_height * i / pier_steps);
    normal.emplace_back(-1, 0);
  }
  for (int i = 1; i <= steps_per_arc; ++i) {  // left arc, centre at (+half, spring)
    const double angle = kPi - (kPi / 3) * i / steps_per_arc;
    const Vec2d dir(std::cos(angle), std::sin(angle));
    centre.push_back(Vec2d(half, spring_height) + span * dir);
    normal.push_back(dir);
  }
  normal.back() = Vec2d(0, 1);  // mitre at the apex
  for (int i = 1; i <= steps_per_arc; ++i) {  // right arc, centre at (-half, spring)
    const double angle = kPi / 3 - (kPi / 3) * i / steps_per_arc;
    const Vec2d dir(std::cos(angle), std::sin(angle));
    centre.push_back(Vec2d(-half, spring_height) + span * dir);
    normal.push_back(dir);
  }
  for (int i = 1; i <= pier_steps; ++i) {  // right pier, springing to bottom
    centre.emplace_back(half, spring_height * (pier_steps - i) / pier_steps);
    normal.emplace_back(1, 0);
  }
  const int material_id = mesh->MaterialIndex(material);
  const int base = static_cast<int>(mesh->positions.size());
  const size_t count = centre.size();
  double arc = 0;
  for (size_t k = 0; k < count; ++k) {
    if (k > 0) arc += (centre[k] - centre[k - 1]).norm();
    // Cross-section corners: (offset along the normal, depth).
    const double corners[4][2] = {{-band / 2, 0}, {band / 2, 0}, {band / 2, depth}, {-band / 2, depth}};
    for (const auto& corner : corners) {
      const Vec2d p = centre[k] + corner[0] * normal[k];
      mesh->positions.emplace_back((origin + p.x() * along + p.y() * up + corner[1] * out).cast<float>());
      mesh->uvs.emplace_back(float(arc / 0.05), float((corner[0] + band / 2) / 0.05 + corner[1] / 0.05));
    }
  }
  auto add = [&](int a, int b, int c) {
    mesh->triangles.emplace_back(a, b, c);
    mesh->material_ids.push_back(material_id);
  };
  for (size_t k = 0; k + 1 < count; ++k) {
    for (int side = 0; side < 4; ++side) {
      const int a = base + int(k) * 4 + side, b = base + int(k) * 4 + (side + 1) % 4;
      const int c = b + 4, d = a + 4;
      add(a, b, c);
      add(a, c, d);
    }
  }
  const int first = base, last = base + int(count - 1) * 4;
  add(first, first + 2, first + 1);
  add(first, first + 3, first + 2);
  add(last, last + 1, last + 2);
  add(last, last + 2, last + 3);
}

// Makes orientation outward (a safety net for the hand-written winding above) and computes
// normals with creases.
void Finish(TriangleMesh* mesh) {
  MeshRepairOptions options;
  options.crease_angle_deg = 35.0;
  RepairMesh(mesh, options);
  mesh->Validate();
}

// Samples f(t) for t in [0, 1] at n + 1 points as (radius, height).
std::vector<Vec2d> SampleProfile(int n, const std::function<Vec2d(double)>& f) {
  std::vector<Vec2d> points;
  for (int i = 0; i <= n; ++i) points.push_back(f(double(i) / n));
  return points;
}

void AppendProfile(std::vector<Vec2d>* profile, const std::vector<Vec2d>& more) {
  for (const Vec2d& p : more) {
    if (profile->empty() || (profile->back() - p).norm() > 1e-9) profile->push_back(p);
  }
}

// An onion dome on a drum: drum radius r at heights z0..z1, bulb up to z_top, then a finial.
std::vector<Vec2d> DomeProfile(double r, double z0, double z1, double z_top, int steps) {
  std::vector<Vec2d> profile = {{0, z0}, {r, z0}};
  AppendProfile(&profile, SampleProfile(4, [&](double t) { return Vec2d(r, z0 + t * (z1 - z0)); }));
  AppendProfile(&profile, {{r * 1.05, z1}});
  AppendProfile(&profile, SampleProfile(steps, [&](double t) {
    // Bulge to 1.2 r, then a concave neck to the tip.
    const double height = z1 + t * (z_top - z1);
    const double radius = 1.05 * r * (std::sin(kPi * std::pow(t, 0.8)) * 0.55 + (1 - t) * 0.5) /
                          0.75 * (1 - std::pow(t, 6) * 0.85);
    return Vec2d(std::max(radius * (1 - t * t * t), 0.0), height);
  }));
  profile.back() = Vec2d(r * 0.06, z_top);
  AppendProfile(&profile, {{r * 0.03, z_top + 0.12 * (z_top - z1)}, {0, z_top + 0.16 * (z_top - z1)}});
  return profile;
}

}  // namespace

std::vector<std::string> BuiltinObjectNames() { return {"vase", "palace", "wall_occluder"}; }

std::optional<TriangleMesh> MakeBuiltinObject(const std::string& name) {
  if (name == "vase") return MakeVase();
  if (name == "palace") return MakePalace();
  if (name == "wall_occluder") return MakeWallOccluder();
  return std::nullopt;
}

TriangleMesh MakeVase() {
  // Outer radius along the height: foot, belly, neck and a flared lip.
  auto outer = [](double z) {
    const double t = z / 0.35;
    return 0.040 + 0.020 * std::sin(kPi * std::min(t / 0.7, 1.0)) * (t < 0.7 ? 1.0 : 0.0) -
           0.015 * std::sin(kPi * std::clamp((t - 0.55) / 0.4, 0.0, 1.0)) +
           0.008 * std::pow(std::max(t - 0.85, 0.0) / 0.15, 2);
  };
  constexpr double kWall = 0.005, kTop = 0.35, kFloor = 0.012;
  std::vector<Vec2d> profile = {{0, 0}};
  AppendProfile(&profile, SampleProfile(23, [&](double t) { return Vec2d(outer(t * kTop), t * kTop); }));
  AppendProfile(&profile, SampleProfile(13, [&](double t) {
    const double z = kTop - t * (kTop - kFloor);
    return Vec2d(outer(z) - kWall, z);
  }));
  AppendProfile(&profile, {{0, kFloor}});
  TriangleMesh mesh;
  AppendRevolution(&mesh, profile, 96, Vec3d::Zero(), "glaze");
  Finish(&mesh);
  return mesh;
}

TriangleMesh MakePalace() {
  TriangleMesh mesh;
  // Plinth and hall.
  AppendBox(&mesh, Vec3d(-0.35, -0.35, 0.0), Vec3d(0.35, 0.35, 0.04), "sandstone", 8, 0.35);
  AppendBox(&mesh, Vec3d(-0.17, -0.17, 0.04), Vec3d(0.17, 0.17, 0.16), "marble", 8, 0.17);
  // Arches on the four facades: a large central iwan and two smaller ones each side.
  for (int side = 0; side < 4; ++side) {
    const double angle = side * kPi / 2;
    const Vec3d out(std::cos(angle), std::sin(angle), 0);
    const Vec3d along(-std::sin(angle), std::cos(angle), 0);
    const Vec3d facade = 0.17 * out + Vec3d(0, 0, 0.04);
    AppendArch(&mesh, facade, along, out, 0.09, 0.03, 0.010, 0.006, "inlay", 24);  // apex below the roof
    for (double offset : {-0.115, 0.115}) {
      AppendArch(&mesh, facade + offset * along, along, out, 0.05, 0.025, 0.006, 0.004, "inlay", 16);
    }
  }
  // Central onion dome on its drum, and four chhatris.
  AppendRevolution(&mesh, DomeProfile(0.095, 0.16, 0.20, 0.31, 40), 56, Vec3d::Zero(), "dome");
  for (int corner = 0; corner < 4; ++corner) {
    const double angle = kPi / 4 + corner * kPi / 2;
    const Vec3d at = 0.17 * std::sqrt(2.0) * 0.72 * Vec3d(std::cos(angle), std::sin(angle), 0);
    AppendRevolution(&mesh, DomeProfile(0.030, 0.16, 0.19, 0.23, 14), 24, at, "dome");
  }
  // Minarets at the plinth corners: a tapering shaft with two balconies and a cupola.
  for (int corner = 0; corner < 4; ++corner) {
    const double angle = kPi / 4 + corner * kPi / 2;
    const Vec3d at = 0.30 * std::sqrt(2.0) * Vec3d(std::cos(angle), std::sin(angle), 0);
    std::vector<Vec2d> profile = {{0, 0.04}};
    auto shaft = [](double z0, double z1, double r0, double r1) {
      return SampleProfile(4, [=](double t) { return Vec2d(r0 + t * (r1 - r0), z0 + t * (z1 - z0)); });
    };
    AppendProfile(&profile, shaft(0.04, 0.12, 0.022, 0.020));
    AppendProfile(&profile, {{0.028, 0.12}, {0.028, 0.13}});
    AppendProfile(&profile, shaft(0.13, 0.21, 0.019, 0.017));
    AppendProfile(&profile, {{0.025, 0.21}, {0.025, 0.22}});
    AppendProfile(&profile, shaft(0.22, 0.27, 0.016, 0.015));
    AppendProfile(&profile, {{0.021, 0.27}});
    AppendProfile(&profile, SampleProfile(8, [](double t) {
      return Vec2d(0.021 * std::cos(t * kPi / 2), 0.27 + 0.035 * std::sin(t * kPi / 2));
    }));
    AppendProfile(&profile, {{0, 0.32}});
    AppendRevolution(&mesh, profile, 28, at, "minaret");
  }
  Finish(&mesh);
  return mesh;
}

TriangleMesh MakeWallOccluder() {
  TriangleMesh mesh;
  // The wall faces -y (towards projectors and viewer); the box stands 0.3 m in front of it.
  AppendBox(&mesh, Vec3d(-0.5, 0.0, 0.0), Vec3d(0.5, 0.03, 0.7), "plaster", 16, 0.5);
  AppendBox(&mesh, Vec3d(-0.1, -0.4, 0.0), Vec3d(0.1, -0.2, 0.3), "checker", 4, 0.2);
  Finish(&mesh);
  return mesh;
}

}  // namespace shaderlamps
