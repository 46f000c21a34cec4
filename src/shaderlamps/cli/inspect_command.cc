#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "shaderlamps/cli/commands.h"
#include "shaderlamps/core/logging.h"
#include "shaderlamps/geometry/builtin_objects.h"
#include "shaderlamps/geometry/mesh_repair.h"
#include "shaderlamps/pipeline/physical_scene.h"
#include "shaderlamps/scene/project.h"

namespace shaderlamps {
namespace {

nlohmann::json TopologyJson(const MeshTopology& t) {
  return {{"triangles", t.num_triangles},
          {"vertices", t.num_vertices},
          {"welded_vertices", t.num_welded_vertices},
          {"edges", t.num_edges},
          {"boundary_edges", t.num_boundary_edges},
          {"nonmanifold_edges", t.num_nonmanifold_edges},
          {"inconsistent_edges", t.num_inconsistent_edges},
          {"inconsistent_manifold_edges", t.num_inconsistent_manifold_edges},
          {"degenerate_triangles", t.num_degenerate_triangles},
          {"components", t.num_components},
          {"closed_components", t.num_closed_components}};
}

nlohmann::json BoundsJson(const Box3d& b) {
  return {{"min", {b.min().x(), b.min().y(), b.min().z()}},
          {"max", {b.max().x(), b.max().y(), b.max().z()}},
          {"size", {b.sizes().x(), b.sizes().y(), b.sizes().z()}}};
}

int InspectMesh(const InspectOptions& options) {
  MeshImportReport import;
  TriangleMesh mesh = ImportMesh(options.path, options.import, &import);
  const Box3d bounds = mesh.Bounds();
  MeshRepairOptions repair_options;
  repair_options.closed_pieces_inward = options.closed_pieces_inward;
  const MeshRepairReport repair = RepairMesh(&mesh, repair_options);
  size_t bad_normals = 0;
  for (const Vec3f& n : mesh.normals) bad_normals += !n.allFinite();
  nlohmann::json j = {{"file", options.path},
                      {"reader", import.reader},
                      {"file_frame", DescribeFrame(import)},
                      {"metres_per_file_unit", import.metres_per_unit},
                      {"import_warnings", import.warnings},
                      {"bounds", BoundsJson(bounds)},
                      {"surface_area", mesh.SurfaceArea()},
                      {"materials", mesh.material_names},
                      {"before_repair", TopologyJson(repair.before)},
                      {"after_repair", TopologyJson(repair.after)},
                      {"repair",
                       {{"removed_degenerate_triangles", repair.removed_degenerate_triangles},
                        {"flipped_triangles", repair.flipped_triangles},
                        {"reoriented_edges", repair.reoriented_edges},
                        {"closed_components_turned_outward", repair.closed_components_turned_outward},
                        {"closed_components_turned_inward", repair.closed_components_turned_inward},
                        {"non_finite_normals", bad_normals}}}};
  if (options.json) {
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  const MeshTopology& b = repair.before;
  const MeshTopology& a = repair.after;
  std::string text = fmt::format("{}: mesh\n", options.path);
  text += fmt::format("  read by               {}\n", import.reader);
  text += fmt::format("  file frame            {}\n", DescribeFrame(import));
  text += fmt::format("  triangles             {}\n", b.num_triangles);
  text += fmt::format("  vertices              {} ({} distinct positions)\n", b.num_vertices, b.num_welded_vertices);
  text += fmt::format("  bounds                [{:.4g}, {:.4g}] x [{:.4g}, {:.4g}] x [{:.4g}, {:.4g}]\n",
                      bounds.min().x(), bounds.max().x(), bounds.min().y(), bounds.max().y(),
                      bounds.min().z(), bounds.max().z());
  text += fmt::format("  size                  {:.4g} x {:.4g} x {:.4g}\n", bounds.sizes().x(),
                      bounds.sizes().y(), bounds.sizes().z());
  text += fmt::format("  materials             {}\n", fmt::join(mesh.material_names, ", "));
  text += fmt::format("  edges                 {}\n", b.num_edges);
  text += fmt::format("  boundary edges        {}\n", b.num_boundary_edges);
  text += fmt::format("  non-manifold edges    {}\n", b.num_nonmanifold_edges);
  text += fmt::format("  inconsistent edges    {} (manifold: {})\n", b.num_inconsistent_edges, b.num_inconsistent_manifold_edges);
  text += fmt::format("  degenerate triangles  {}\n", b.num_degenerate_triangles);
  text += fmt::format("  pieces                {} ({} closed)\n", b.num_components, b.num_closed_components);
  text += "repair\n";
  text += fmt::format("  re-oriented edges     {}\n", repair.reoriented_edges);
  text += fmt::format("  flipped triangles     {}\n", repair.flipped_triangles);
  if (options.closed_pieces_inward) {
    text += fmt::format("  closed pieces turned inward {}\n", repair.closed_components_turned_inward);
  } else {
    text += fmt::format("  closed pieces turned outward {}\n", repair.closed_components_turned_outward);
  }
  text += fmt::format("  removed degenerate    {}\n", repair.removed_degenerate_triangles);
  text += fmt::format("  inconsistent after    {} (manifold: {}; edges shared by 3+ faces keep some)\n",
                      a.num_inconsistent_edges, a.num_inconsistent_manifold_edges);
  text += fmt::format("  normals               {} computed, {} non-finite\n", mesh.normals.size(), bad_normals);
  std::printf("%s", text.c_str());
  return 0;
}

int InspectProject(const InspectOptions& options) {
  const Project project = ReadProject(options.path);
  nlohmann::json j = {{"file", options.path}, {"name", project.name}, {"valid", true}};
  std::vector<std::string> warnings;
  std::vector<std::vector<std::string>> groups;  // per object
  Box3d bounds;  // of the placed objects
  for (size_t o = 0; o < project.objects.size(); ++o) {
    const PhysicalObject& object = project.objects[o];
    TriangleMesh mesh = object.builtin.empty() ? ImportMesh(project.Resolve(object.mesh_file), object.import)
                                               : *MakeBuiltinObject(object.builtin);
    mesh.Transform(object.world_from_object);
    bounds.extend(mesh.Bounds());
    groups.push_back(mesh.material_names);
    // What the render, simulate and evaluate jobs drop, in their words.
    for (const UnusableTexture& unusable : UnusableTextures(project, o, mesh)) warnings.push_back(unusable.warning);
    j["objects"].push_back({{"name", object.name},
                            {"source", object.builtin.empty() ? object.mesh_file : "builtin:" + object.builtin},
                            {"triangles", mesh.num_triangles()},
                            {"materials", mesh.material_names},
                            {"reflectance", object.reflectance},
                            {"bounds", BoundsJson(mesh.Bounds())}});
  }
  for (const std::string& warning : MaterialsOnNoObject(project, groups)) warnings.push_back(warning);
  for (const std::string& warning : SpotLightsMissingTheObjects(project, bounds)) warnings.push_back(warning);
  for (const Projector& p : project.projectors) {
    nlohmann::json jp = {{"name", p.name}, {"resolution", {p.width, p.height}}, {"calibrated", p.IsCalibrated()}};
    if (p.intrinsics) {
      jp["fx"] = p.intrinsics->fx;
      jp["fy"] = p.intrinsics->fy;
      jp["cx"] = p.intrinsics->cx;
      jp["cy"] = p.intrinsics->cy;
    }
    if (p.proj_from_world) {
      const Vec3d c = p.CentreInWorld();
      jp["centre"] = {c.x(), c.y(), c.z()};
    }
    if (!p.fiducials_file.empty()) jp["fiducials"] = p.fiducials_file;
    j["projectors"].push_back(jp);
  }
  for (const Viewer& v : project.viewers) {
    j["viewers"].push_back({{"name", v.name}, {"position", {v.position.x(), v.position.y(), v.position.z()}}});
  }
  j["materials"] = project.appearance.materials.size();
  j["lights"] = project.appearance.lights.size();
  j["warnings"] = warnings;
  if (options.json) {
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::string text = fmt::format("{}: project '{}' (schema {}), valid\n", options.path, project.name, project.schema_version);
  for (const auto& o : j["objects"]) {
    text += fmt::format("  object     {:<14} {} triangles, k_u {:.3g}, from {}\n", o["name"].get<std::string>(),
                        o["triangles"].get<size_t>(), o["reflectance"].get<double>(), o["source"].get<std::string>());
  }
  for (const Projector& p : project.projectors) {
    text += fmt::format("  projector  {:<14} {}x{}", p.name, p.width, p.height);
    if (p.intrinsics) text += fmt::format(", fx {:.1f} fy {:.1f} cx {:.1f} cy {:.1f}", p.intrinsics->fx, p.intrinsics->fy, p.intrinsics->cx, p.intrinsics->cy);
    if (p.proj_from_world) {
      const Vec3d c = p.CentreInWorld();
      text += fmt::format(", centre ({:.3f}, {:.3f}, {:.3f})", c.x(), c.y(), c.z());
    }
    if (!p.fiducials_file.empty()) text += ", fiducials " + p.fiducials_file;
    text += "\n";
  }
  for (const Viewer& v : project.viewers) {
    text += fmt::format("  viewer     {:<14} at ({:.3f}, {:.3f}, {:.3f})\n", v.name, v.position.x(), v.position.y(), v.position.z());
  }
  text += fmt::format("  appearance {} materials, {} lights\n", project.appearance.materials.size(), project.appearance.lights.size());
  for (const auto& w : warnings) text += "  warning: " + w + "\n";
  std::printf("%s", text.c_str());
  return 0;
}

}  // namespace

int RunInspect(const InspectOptions& options) {
  const std::string ext = std::filesystem::path(options.path).extension().string();
  if (ext == ".json") {
    if (options.closed_pieces_inward) {
      throw InputError("--closed-pieces", "applies to a mesh file; a project's objects say it as \"closed_pieces\"");
    }
    if (options.import.unit_scale != 1.0) {
      throw InputError("--unit-scale", "applies to a mesh file; a project's objects say it as \"unit_scale\"");
    }
    if (options.import.up_axis != UpAxis::kAuto) {
      throw InputError("--up-axis", "applies to a mesh file; a project's objects say it as \"up_axis\"");
    }
    return InspectProject(options);
  }
  return InspectMesh(options);
}

}  // namespace shaderlamps
