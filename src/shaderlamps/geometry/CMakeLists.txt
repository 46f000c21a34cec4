sl_add_module(
  NAME geometry
  SOURCES assimp_words.cc builtin_objects.cc fbx_check.cc isolated_read.cc mesh_io.cc mesh_repair.cc pinhole_camera.cc projection_matrix.cc
          preview_render.cc ray_caster.cc rigid3.cc triangle_mesh.cc
  DEPS shaderlamps_core shaderlamps_image Eigen3::Eigen
  PRIVATE_DEPS assimp::assimp embree pugixml::pugixml ZLIB::ZLIB
  TESTS builtin_objects_test.cc fbx_check_test.cc isolated_read_test.cc mesh_io_test.cc mesh_repair_test.cc pinhole_camera_test.cc
        projection_matrix_test.cc ray_caster_test.cc rigid3_test.cc triangle_mesh_test.cc
)
