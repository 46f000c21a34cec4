#include "shaderlamps/pipeline/physical_scene.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include "shaderlamps/geometry/mesh_repair.h"
#include "shaderlamps/pipeline/example_projects_for_tests.h"

namespace shaderlamps {
namespace {

// A textured material or a reflectance texture on a mesh without texture coordinates (an STL
// file) is dropped with a warning naming the object, so that every part of the pipeline shades
// that object with the material's colour; the same textures on the vase (which has UVs) stay.
TEST(ResolveSceneAppearance, DropsTexturesOfMeshesWithoutTextureCoordinates) {
  Project project = SmallExample("vase_2proj.json", 64);
  ASSERT_EQ(project.objects.size(), 1u);
  project.objects[0].reflectance_texture = "builtin:plaster";
  PhysicalObject tetrahedron;
  tetrahedron.name = "tetrahedron";
  tetrahedron.mesh_file = std::string(SL_SOURCE_DIR) + "/tests/data/valid/tetrahedron_binary.stl";
  tetrahedron.reflectance_texture = "builtin:plaster";
  project.objects.push_back(tetrahedron);

  testing::internal::CaptureStderr();
  const PhysicalScene scene = BuildPhysicalScene(project);
  ASSERT_EQ(scene.meshes.size(), 2u);
  ASSERT_TRUE(scene.meshes[0].has_uvs());
  ASSERT_FALSE(scene.meshes[1].has_uvs());
  ASSERT_EQ(scene.meshes[1].material_names.size(), 1u);
  Material textured;
  textured.group = scene.meshes[1].material_names[0];
  textured.texture = "builtin:checker";
  project.appearance.materials.push_back(textured);
  const ResolvedAppearance appearance = ResolveSceneAppearance(project, scene);
  const std::string log = testing::internal::GetCapturedStderr();

  EXPECT_NE(scene.reflectance_textures[0], nullptr);
  EXPECT_EQ(scene.reflectance_textures[1], nullptr);
  ASSERT_EQ(appearance.materials.size(), 2u);
  EXPECT_NE(appearance.materials[0][0].texture, nullptr) << "the vase's glaze keeps its texture";
  ASSERT_EQ(appearance.materials[1].size(), 1u);
  EXPECT_EQ(appearance.materials[1][0].texture, nullptr);
  EXPECT_EQ(appearance.materials[1][0].material.albedo, textured.color);
  EXPECT_NE(log.find("object 'tetrahedron' has no texture coordinates: its reflectance_texture 'builtin:plaster' "
                     "is ignored"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("object 'tetrahedron' has no texture coordinates: the texture of its material '" +
                     textured.group + "' is ignored"),
            std::string::npos)
      << log;
  EXPECT_EQ(log.find("vase"), std::string::npos) << log;
}

// A material whose group no object has (a misspelt group: the group it meant gets the default
// material) is a warning naming the material's place in the project and the groups there are,
// in the words `inspect` uses; the materials that match say nothing.
TEST(ResolveSceneAppearance, WarnsOfMaterialsOnNoObject) {
  Project project = SmallExample("palace_3proj.json", 64);
  const PhysicalScene scene = BuildPhysicalScene(project);
  ASSERT_EQ(scene.meshes.size(), 1u);
  ASSERT_GE(project.appearance.materials.size(), 2u);
  project.appearance.materials[1].group = "marbel";
  testing::internal::CaptureStderr();
  const ResolvedAppearance appearance = ResolveSceneAppearance(project, scene);
  const std::string log = testing::internal::GetCapturedStderr();
  const std::string expected = "material group 'marbel' (/appearance/materials/1) is on no object (the objects' groups: " +
                               fmt::format("{}", fmt::join(scene.meshes[0].material_names, ", ")) + ")";
  EXPECT_EQ(MaterialsOnNoObject(project, {scene.meshes[0].material_names}), std::vector<std::string>{expected});
  EXPECT_NE(log.find(expected), std::string::npos) << log;
  EXPECT_EQ(log.find("sandstone'"), std::string::npos) << log;
  // The group it meant shades with the default material.
  const std::vector<std::string>& names = scene.meshes[0].material_names;
  const size_t marble = std::find(names.begin(), names.end(), "marble") - names.begin();
  ASSERT_LT(marble, names.size());
  EXPECT_EQ(appearance.materials[0][marble].material.albedo, Material().color);
  EXPECT_EQ(appearance.materials[0][marble].texture, nullptr);
}

// A spot light whose cone misses the objects' bounding sphere gets a warning naming it and by
// how much it misses; one aimed at the objects, a wide one beside them, one among them and the
// other kinds of light say nothing.
TEST(SpotLightsMissingTheObjects, NamesTheSpotsAimedPastTheObjects) {
  Project project = SmallExample("vase_2proj.json", 64);
  const PhysicalScene scene = BuildPhysicalScene(project);
  const Vec3d centre = scene.bounds.center();
  const double radius = 0.5 * scene.bounds.sizes().norm();
  VirtualLight spot;
  spot.type = VirtualLight::Type::kSpot;
  spot.position = centre + Vec3d(0, -4 * radius, 0);
  spot.outer_cone_deg = 20;
  const double sphere_deg = std::asin(0.25) * 180 / M_PI;  // the sphere seen from 4 radii
  VirtualLight at = spot, away = spot, beside = spot, wide = spot, among = spot;
  at.direction = Vec3d::UnitY();
  away.direction = -Vec3d::UnitY();
  beside.direction = Vec3d::UnitZ();  // 90 degrees off the centre
  wide.direction = Vec3d::UnitZ();
  wide.outer_cone_deg = 90 - sphere_deg + 0.5;
  among.position = centre + Vec3d(0, 0, 0.5 * radius);
  among.direction = Vec3d::UnitZ();
  VirtualLight point;
  point.position = spot.position;
  project.appearance.lights = {at, away, beside, wide, among, point};
  const std::vector<std::string> warnings = SpotLightsMissingTheObjects(project, scene.bounds);
  ASSERT_EQ(warnings.size(), 2u) << fmt::format("{}", fmt::join(warnings, "\n"));
  const Vec3d& p = spot.position;
  EXPECT_EQ(warnings[0], fmt::format("spot light /appearance/lights/1 at [{:g}, {:g}, {:g}] lights none of the objects: "
                                     "its 20-degree cone about [0, -1, 0] passes {:.1f} degrees beside them",
                                     p.x(), p.y(), p.z(), 180 - sphere_deg - 20));
  EXPECT_EQ(warnings[1], fmt::format("spot light /appearance/lights/2 at [{:g}, {:g}, {:g}] lights none of the objects: "
                                     "its 20-degree cone about [0, 0, 1] passes {:.1f} degrees beside them",
                                     p.x(), p.y(), p.z(), 90 - sphere_deg - 20));
  // The jobs say so as they resolve the appearance.
  testing::internal::CaptureStderr();
  ResolveSceneAppearance(project, scene);
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find(warnings[0]), std::string::npos) << log;
  EXPECT_NE(log.find(warnings[1]), std::string::npos) << log;
}

// A projector whose coverage lights no pixel gets a warning naming it, saying whether it sees
// the objects at all; one that lights a pixel gets none.
TEST(ProjectorsLightingNothing, NamesTheProjectorsWithoutALitPixel) {
  const Project project = SmallExample("palace_3proj.json", 64);
  ASSERT_EQ(project.projectors.size(), 3u);
  auto coverage = [](std::vector<int> object_id, std::vector<uint8_t> lit) {
    Coverage c;
    c.width = static_cast<int>(object_id.size());
    c.height = 1;
    c.object_id = std::move(object_id);
    c.lit = std::move(lit);
    return c;
  };
  const std::vector<Coverage> coverages = {coverage({-1, -1, -1}, {0, 0, 0}), coverage({0, 0, -1}, {0, 1, 0}),
                                           coverage({0, -1, 0}, {0, 0, 0})};
  const std::vector<std::string> warnings = ProjectorsLightingNothing(project, coverages);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[0], "projector '" + project.projectors[0].name +
                             "' lights none of the objects (none of its 3x1 pixels sees them): check its pose and "
                             "intrinsics");
  EXPECT_EQ(warnings[1], "projector '" + project.projectors[2].name +
                             "' lights none of the objects (2 of its 3x1 pixels see a surface, none facing it within "
                             "theta_max 60 degrees): check its pose and intrinsics");
}

// A room modelled as one closed box (an OBJ of 8 corners and 12 triangles, faces pointing in):
// repaired as it comes, its closed piece is turned outward and a projector inside lights none
// of it (and is warned of); with "closed_pieces": "inward" the walls face the room and the
// projector lights the wall it looks at, as the CPU ray caster's coverage says.
TEST(BuildPhysicalScene, ClosedPiecesInwardKeepARoomSeenFromInside) {
  const std::filesystem::path dir = std::filesystem::path(SL_TEST_OUTPUT_DIR) / "physical_scene";
  std::filesystem::create_directories(dir);
  const std::string room_file = (dir / "room.obj").string();
  {
    std::ofstream obj(room_file);
    for (int c = 0; c < 8; ++c) obj << "v " << (c & 1 ? 1.0 : -1.0) << " " << (c & 2 ? 1.5 : -1.5) << " " << (c & 4 ? 2.5 : 0.0) << "\n";
    // Two triangles per wall, counter-clockwise seen from inside.
    for (const char* faces : {"f 1 2 4\nf 1 4 3\n", "f 5 7 8\nf 5 8 6\n", "f 1 5 6\nf 1 6 2\n", "f 3 4 8\nf 3 8 7\n",
                              "f 1 3 7\nf 1 7 5\n", "f 2 6 8\nf 2 8 4\n"}) {
      obj << faces;
    }
  }
  PinholeCamera camera;
  camera.width = 64;
  camera.height = 48;
  camera.fx = camera.fy = 60;
  camera.cx = 32;
  camera.cy = 24;
  const Rigid3d pose = LookAt(Vec3d(0, -1.0, 1.2), Vec3d(0, 1.5, 1.2), Vec3d::UnitZ());
  for (const bool inward : {false, true}) {
    Project project;
    project.file = "room.json";
    PhysicalObject room;
    room.name = "room";
    room.mesh_file = room_file;
    room.import.up_axis = UpAxis::kZ;
    room.closed_pieces_inward = inward;
    project.objects = {room};
    Projector projector;
    projector.name = "inside";
    projector.width = camera.width;
    projector.height = camera.height;
    project.projectors = {projector};
    const PhysicalScene scene = BuildPhysicalScene(project);
    ASSERT_EQ(scene.meshes.size(), 1u);
    EXPECT_EQ(IsClosedAndOutward(scene.meshes[0]), !inward);
    const Coverage coverage = ComputeCoverageRayCast(*scene.caster, camera, pose, CoverageOptions());
    size_t hits = 0;
    for (size_t i = 0; i < coverage.object_id.size(); ++i) hits += coverage.Hit(i);
    EXPECT_EQ(hits, coverage.object_id.size()) << inward;
    const std::vector<std::string> warnings = ProjectorsLightingNothing(project, {coverage});
    if (inward) {
      EXPECT_GT(coverage.NumLit(), coverage.object_id.size() / 2);
      EXPECT_TRUE(warnings.empty());
    } else {
      EXPECT_EQ(coverage.NumLit(), 0u);
      EXPECT_EQ(warnings.size(), 1u);
    }
  }
}

}  // namespace
}  // namespace shaderlamps
