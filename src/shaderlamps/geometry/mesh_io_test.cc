#include "shaderlamps/geometry/mesh_io.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <tuple>

#include <assimp/Importer.hpp>
#include <assimp/importerdesc.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "shaderlamps/core/atomic_file.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/geometry/builtin_objects.h"
#include "shaderlamps/geometry/mesh_repair.h"
#include "shaderlamps/geometry/triangle_mesh_testing.h"

namespace shaderlamps {
namespace {

std::string OutPath(const std::string& name) {
  auto dir = std::filesystem::path(SL_TEST_OUTPUT_DIR) / "mesh_io";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(ExportMesh, RoundTripsThroughEveryWrittenFormat) {
  const TriangleMesh vase = MakeVase();
  for (const char* ext : {".ply", ".obj", ".stl", ".glb"}) {
    const std::string path = OutPath(std::string("vase") + ext);
    ExportMesh(path, vase);
    const TriangleMesh back = ImportMesh(path);
    EXPECT_EQ(back.num_triangles(), vase.num_triangles()) << ext;
    EXPECT_LT((back.Bounds().min() - vase.Bounds().min()).norm(), 1e-6) << ext;
    EXPECT_LT((back.Bounds().max() - vase.Bounds().max()).norm(), 1e-6) << ext;
    EXPECT_NEAR(back.SurfaceArea(), vase.SurfaceArea(), 1e-6 * vase.SurfaceArea()) << ext;
    if (std::string(ext) != ".stl") {
      EXPECT_TRUE(back.has_uvs()) << ext;
    }
  }
}

// A GLB file is written y up, as glTF has it: read as it is stored (up axis z), the world's
// height is the file's y and the world's y its -z; read by default, it is the mesh again.
TEST(ExportMesh, GlbIsWrittenYUp) {
  const std::string path = OutPath("tall.glb");
  TriangleMesh mesh;
  mesh.material_names = {"m"};
  mesh.positions = {{0, 0, 0}, {0.5f, 0, 0}, {0, 0.25f, 2}};
  mesh.uvs = {{0.1f, 0.2f}, {0.9f, 0.2f}, {0.1f, 0.7f}};
  mesh.triangles = {{0, 1, 2}};
  mesh.material_ids = {0};
  ExportMesh(path, mesh);
  const TriangleMesh stored = ImportMesh(path, {.up_axis = UpAxis::kZ});
  EXPECT_NEAR(stored.Bounds().max().y(), 2.0, 1e-6);
  EXPECT_NEAR(stored.Bounds().min().z(), -0.25, 1e-6);
  const TriangleMesh back = ImportMesh(path);
  EXPECT_LT((back.Bounds().max() - Vec3d(0.5, 0.25, 2)).norm(), 1e-6);
  EXPECT_LT(back.Bounds().min().norm(), 1e-6);
  // Each vertex keeps its texture coordinates (v = 0 at the bottom both ways).
  ASSERT_EQ(back.num_vertices(), 3u);
  ASSERT_TRUE(back.has_uvs());
  for (size_t v = 0; v < 3; ++v) {
    for (size_t k = 0; k < 3; ++k) {
      if ((back.positions[v] - mesh.positions[k]).norm() < 1e-6f) {
        EXPECT_LT((back.uvs[v] - mesh.uvs[k]).norm(), 1e-6f) << back.uvs[v].transpose();
      }
    }
  }
}

TEST(ImportMesh, AppliesUnitScaleAndUpAxis) {
  const std::string path = OutPath("up.ply");
  TriangleMesh mesh;
  mesh.material_names = {"m"};
  mesh.positions = {{0, 0, 0}, {1000, 0, 0}, {0, 1000, 0}};
  mesh.triangles = {{0, 1, 2}};
  mesh.material_ids = {0};
  ExportMesh(path, mesh);
  const TriangleMesh z_up = ImportMesh(path, {.unit_scale = 0.001, .up_axis = UpAxis::kY});
  // The file's +y (up) becomes +z.
  EXPECT_NEAR(z_up.Bounds().max().z(), 1.0, 1e-6);
  EXPECT_NEAR(z_up.Bounds().max().x(), 1.0, 1e-6);
  EXPECT_NEAR(z_up.Bounds().max().y(), 0.0, 1e-6);
}

TEST(ImportMesh, ReadsAValidAsciiPlyThroughTheHeaderChecks) {
  const std::string path = OutPath("ascii.ply");
  WriteFileAtomically(path,
                      "ply\nformat ascii 1.0\ncomment a unit quad\nelement vertex 4\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                      "end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  const TriangleMesh mesh = ImportMesh(path);
  EXPECT_EQ(mesh.num_triangles(), 2u);
  EXPECT_NEAR(mesh.SurfaceArea(), 1.0, 1e-6);
}

// A PLY under another name is checked as a PLY: Assimp reads a file by its content when the
// importers of its extension refuse it, and its PLY parser takes any file with "ply" in its
// first 200 bytes. Fuzzer finds: it did not return on the header of a broken PLY named .glb,
// and crashed on one named .gltf whose first line was "ply\x02ply".
TEST(ImportMesh, PlyContentIsCheckedWhateverTheName) {
  const std::string dir = std::string(SL_SOURCE_DIR) + "/tests/data/broken/";
  for (const auto& [name, message] :
       {std::pair<std::string, std::string>{"ply_content_named_glb.glb", "PLY header line 4: property of unknown type 'ft'"},
        {"ply_magic_named_gltf.gltf", "PLY header line 1: control character 0x02, expected text"}}) {
    try {
      ImportMesh(dir + name);
      ADD_FAILURE() << "expected an InputError for " << name;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), dir + name + ": " + message);
    }
  }
  // A sound PLY under the name still reads (Assimp's choice by content).
  const std::string path = OutPath("quad_named.glb");
  WriteFileAtomically(path,
                      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  EXPECT_EQ(ImportMesh(path).num_triangles(), 2u);
}

// The header is read as the PLY specification has it: comment and obj_info lines, CRLF line
// ends and trailing blanks are fine; a line with no header keyword (Assimp crashed on one,
// a fuzzer's find) is an error naming the line.
TEST(ImportMesh, PlyHeaderFollowsTheSpecification) {
  const std::string path = OutPath("crlf.ply");
  WriteFileAtomically(path,
                      "ply\r\nformat ascii 1.0 \r\ncomment made by hand\r\nobj_info a unit quad\r\nelement vertex 4\r\n"
                      "property float x\r\nproperty float y\r\nproperty float z\r\nelement face 1\r\n"
                      "property list uchar int vertex_indices\r\nend_header\r\n0 0 0\r\n1 0 0\r\n1 1 0\r\n0 1 0\r\n4 0 1 2 3\r\n");
  EXPECT_EQ(ImportMesh(path).num_triangles(), 2u);
  const std::string broken = std::string(SL_SOURCE_DIR) + "/tests/data/broken/stray_header_line.ply";
  try {
    ImportMesh(broken);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), broken + ": PLY header line 7: 'el?ment' is not a header keyword (expected "
                                              "format, element, property, comment, obj_info or end_header)");
  }
  // A NUL inside an element's name: Assimp's parser took a count of 11 billion from it.
  const std::string nul = std::string(SL_SOURCE_DIR) + "/tests/data/broken/nul_in_header.ply";
  try {
    ImportMesh(nul);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), nul + ": PLY header line 7: control character 0x00, expected text");
  }
}

// Each PLY header line holds its keyword's words and nothing more, element counts are whole
// numbers, and no element or property of an element is named twice. A fuzzer's find
// (two_vertex_elements.ply, valgrind): two vertex elements, of 3 and then 4 vertices, made
// Assimp write the second's past the vertex array it had made for the first; in the fuzzer's
// file an element line whose count was the word "list" had passed as a count of 0.
TEST(ImportMesh, PlyHeaderLinesHoldTheirWordsAndNamesOnce) {
  const auto ply = [](const std::string& format, const std::string& vertex, const std::string& x,
                      const std::string& extra_property) {
    return "ply\n" + format + "\n" + vertex + "\n" + x + "\nproperty float y\nproperty float z\n" + extra_property +
           "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  };
  const std::string format = "format ascii 1.0", vertex = "element vertex 3", x = "property float x";
  const std::string sound = OutPath("sound_header.ply");
  WriteFileAtomically(sound, ply(format, vertex, x, ""));
  EXPECT_EQ(ImportMesh(sound).num_triangles(), 1u);
  for (const auto& [name, text, expected] : {
           std::tuple<std::string, std::string, std::string>{
               "count_word.ply", ply(format, "element vertex list", x, ""),
               "PLY header line 3: element 'vertex' has the count 'list', expected a whole number"},
           {"count_fraction.ply", ply(format, "element vertex 3.5", x, ""),
            "PLY header line 3: element 'vertex' has the count '3.5', expected a whole number"},
           {"count_negative.ply", ply(format, "element vertex -3", x, ""),
            "PLY header line 3: element 'vertex' has the count '-3', expected a whole number"},
           {"element_extra.ply", ply(format, "element vertex 3 more", x, ""),
            "PLY header line 3: text after the element's count ('more')"},
           {"property_extra.ply", ply(format, vertex, "property float x y", ""),
            "PLY header line 4: text after the property's name ('y')"},
           {"format_extra.ply", ply("format ascii 1.0 x", vertex, x, ""),
            "PLY header line 2: text after the format's version ('x')"},
           {"property_twice.ply", ply(format, vertex, x, "property float x\n"),
            "PLY header line 7: a second property 'x' in element 'vertex'"}}) {
    const std::string path = OutPath(name);
    WriteFileAtomically(path, text);
    EXPECT_EQ(ImportMeshError(path), path + ": " + expected) << name;
  }
  const std::string found = std::string(SL_SOURCE_DIR) + "/tests/data/broken/two_vertex_elements.ply";
  EXPECT_EQ(ImportMeshError(found),
            found + ": PLY header line 7: a second element 'vertex' (Assimp's PLY reader does not take an element twice)");
}

// Assimp 5.2's PLY reader misreads every element after one it does not know: before the
// faces it made them degenerate triangles, before the vertices it aborted (a fuzzer's find,
// kept in tests/data/broken). Such an element is refused unless it comes after the elements
// Assimp reads; there, and with no entries, it is harmless.
TEST(ImportMesh, PlyElementsAssimpDoesNotKnowComeLast) {
  const std::string vertex_header = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string face_header = "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string vertex_data = "0 0 0\n1 0 0\n0 1 0\n", face_data = "3 0 1 2\n";
  // The file with `extra_header`/`extra_data` first, between the vertices and faces, or last.
  const auto ascii = [&](const std::string& extra_header, const std::string& extra_data, int at) {
    std::string header = "ply\nformat ascii 1.0\n", data;
    for (int part = 0; part < 3; ++part) {
      if (part == at) header += extra_header, data += extra_data;
      header += part == 0 ? vertex_header : part == 1 ? face_header : "";
      data += part == 0 ? vertex_data : part == 1 ? face_data : "";
    }
    return header + "end_header\n" + data;
  };
  const std::string foo = "element foo 2\nproperty float bar\n", foo_data = "5\n6\n";
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"unknown_last.ply", ascii(foo, foo_data, 2)},
                                   {"unknown_empty_first.ply", ascii("element foo 0\nproperty float bar\n", "", 0)},
                                   {"edge_first.ply", ascii("element edge 1\nproperty int vertex1\nproperty int vertex2\n",
                                                            "0 1\n", 0)},
                                   {"material_between.ply",
                                    ascii("element material 1\nproperty float ambient_red\n", "0.5\n", 1)}}) {
    const std::string path = OutPath(name);
    WriteFileAtomically(path, text);
    EXPECT_EQ(ImportMesh(path).num_triangles(), 1u) << name;
  }
  // Binary: the vertices, an unknown element of one float, the face.
  std::string binary = "ply\nformat binary_little_endian 1.0\n" + vertex_header + "element foo 1\nproperty float bar\n" +
                       face_header + "end_header\n";
  const float vertices[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0}, bar = 5;
  const int32_t indices[3] = {0, 1, 2};
  binary.append(reinterpret_cast<const char*>(vertices), sizeof(vertices));
  binary.append(reinterpret_cast<const char*>(&bar), sizeof(bar));
  binary += char(3);
  binary.append(reinterpret_cast<const char*>(indices), sizeof(indices));
  for (const auto& [name, text, expected] : {
           std::tuple<std::string, std::string, std::string>{
               "unknown_first.ply", ascii(foo, foo_data, 0),
               "PLY header line 5: element 'vertex' follows element 'foo' (line 3), which Assimp's PLY reader does "
               "not know and misreads what comes after; expected 'foo' after the vertex, face, tristrips, edge and "
               "material elements"},
           {"unknown_between.ply", ascii(foo, foo_data, 1),
            "PLY header line 9: element 'face' follows element 'foo' (line 7), which Assimp's PLY reader does not "
            "know and misreads what comes after; expected 'foo' after the vertex, face, tristrips, edge and material "
            "elements"},
           {"capital_edge_between.ply", ascii("element Edge 1\nproperty float bar\n", "5\n", 1),
            "PLY header line 9: element 'face' follows element 'Edge' (line 7), which Assimp's PLY reader does not "
            "know and misreads what comes after; expected 'Edge' after the vertex, face, tristrips, edge and material "
            "elements"},
           {"unknown_between_binary.ply", binary,
            "PLY header line 9: element 'face' follows element 'foo' (line 7), which Assimp's PLY reader does not "
            "know and misreads what comes after; expected 'foo' after the vertex, face, tristrips, edge and material "
            "elements"}}) {
    const std::string path = OutPath(name);
    WriteFileAtomically(path, text);
    EXPECT_EQ(ImportMeshError(path), path + ": " + expected) << name;
  }
  const std::string found = std::string(SL_SOURCE_DIR) + "/tests/data/broken/unknown_element_before_faces.ply";
  EXPECT_EQ(ImportMeshError(found),
            found + ": PLY header line 11: element 'face' follows element 'verte\\x8cx' (line 7), which Assimp's PLY "
                    "reader does not know and misreads what comes after; expected 'verte\\x8cx' after the vertex, "
                    "face, tristrips, edge and material elements");
}

// Assimp 5.2's OBJ reader drops a vertex line of other than 3, 4 or 6 numbers as it counts
// them ("v .5 0 0", a fifth number) and skips an indented line (and a first line after a
// UTF-8 byte order mark), so a later face took the wrong vertices without a word; it takes an out-of-range texture coordinate index silently,
// and its face errors name no line. Every refused case below is one it misread or refused
// without naming the line (tried on the release CLI); the sound files read as written.
TEST(ImportMesh, ObjLinesAreCheckedAsAssimpReadsThem) {
  const std::string tetrahedron = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  const std::string blender =  // as Blender writes one, less the numbers' precision
      "# Blender 3.4.1\nmtllib cube.mtl\no Tetrahedron\nv 0.000000 0.000000 0.000000\nv 1.000000 0.000000 0.000000\n"
      "v 0.000000 1.000000 0.000000\nv 0.000000 0.000000 1.000000\nvn -0.0000 -0.0000 -1.0000\n"
      "vn 0.5774 0.5774 0.5774\nvt 0.125 0.25\nvt 0.875 0.25\nvt 0.125 0.75\ns 0\nusemtl Material\n"
      "f 1/1/1 3/3/1 2/2/1\nf 2/2/2 3/3/2 4/1/2\nf 1/1/1 4/1/1 3/3/1\nf 1/1/1 2/2/1 4/1/1\n";
  const std::string various =  // CRLF, tabs, w, colours, a comma, counting back, ahead, joined lines
      "v 0 0 0 1\r\nv\t2 0 0 2\r\nv 0 1 0 0.5 0.5 0.5\r\nf -3 -2 -1\r\nf 1 2 \\\r\n 4\r\nv 0,0 0 1 x\r\n"
      "f 1/1 2 3\r\n";
  for (const auto& [name, text, triangles, corner] :
       {std::tuple<std::string, std::string, size_t, Vec3d>{"blender.obj", blender, 4, Vec3d(1, 1, 1)},
        {"various.obj", various, 3, Vec3d(1, 1, 1)},
        {"marked_comment.obj", "\xef\xbb\xbf# a byte order mark before a comment\n" + tetrahedron + "f 1 2 3\n", 1,
         Vec3d(1, 1, 0)}}) {
    const std::string path = OutPath(name);
    WriteFileAtomically(path, text);
    const TriangleMesh mesh = ImportMesh(path);
    EXPECT_EQ(mesh.num_triangles(), triangles) << name;
    EXPECT_NEAR((mesh.Bounds().max() - corner).norm(), 0.0, 1e-12) << name;
    EXPECT_NEAR(mesh.Bounds().min().norm(), 0.0, 1e-12) << name;
  }
  const std::string face = "f 1 2 3\n";
  for (const auto& [name, text, expected] : {
           std::tuple<std::string, std::string, std::string>{
               "leading_dot.obj", "v 0 0 0\nv .5 0 0\nv 0 1 0\n" + face,
               ":2: OBJ vertex of 2 numbers as Assimp's OBJ reader counts them (words beginning with a digit or a "
               "sign); it reads 3 (x y z), 4 (x y z w) or 6 (x y z r g b) and drops any other vertex, which shifts "
               "the later ones ('.5' does not count: write 0.5)"},
           {"five_numbers.obj", "v 0 0 0\nv 7 7 7 7 7\n" + tetrahedron + face,
            ":2: OBJ vertex of 5 numbers as Assimp's OBJ reader counts them (words beginning with a digit or a "
            "sign); it reads 3 (x y z), 4 (x y z w) or 6 (x y z r g b) and drops any other vertex, which shifts the "
            "later ones"},
           {"word.obj", "v 0 0 0\nv 1 x 0\nv 0 1 0\n" + face,
            ":2: OBJ vertex of 2 numbers as Assimp's OBJ reader counts them (words beginning with a digit or a "
            "sign); it reads 3 (x y z), 4 (x y z w) or 6 (x y z r g b) and drops any other vertex, which shifts the "
            "later ones ('x' is not a number)"},
           {"comment_counted.obj", "v 1 0 0 # 5\n" + tetrahedron + face,
            ":1: OBJ vertex: '#' is not a number (expected 4 numbers, the vertex's x y z w)"},
           {"indented_vertex.obj", "v 0 0 0\n  v 1 0 0\n" + tetrahedron + face,
            ":2: OBJ 'v' line indented; Assimp's OBJ reader skips a line that does not begin with its keyword "
            "(expected 'v' first on the line)"},
           {"indented_face.obj", tetrahedron + "\tf 1 2 3\n",
            ":5: OBJ 'f' line indented; Assimp's OBJ reader skips a line that does not begin with its keyword "
            "(expected 'f' first on the line)"},
           {"byte_order_mark.obj", "\xef\xbb\xbfv 5 5 5\n" + tetrahedron + face,
            ":1: OBJ 'v' line after a UTF-8 byte order mark; Assimp's OBJ reader skips a line that does not begin "
            "with its keyword (expected 'v' first on the line: save the file without the mark)"},
           {"two_vertices.obj", tetrahedron + "f 1 2\n", ":5: OBJ face of 2 vertices, expected 3 or more"},
           {"plus.obj", tetrahedron + "f 1 2 +3\n", ":5: OBJ face vertex '+3': the vertex index is not a whole number"},
           {"zero.obj", tetrahedron + "f 0 1 2\n", ":5: OBJ face vertex '0': vertex index 0 or past 2^64; OBJ counts from 1"},
           {"out_of_range.obj", tetrahedron + "f 1 2 9\n",
            ":5: OBJ face vertex '9': vertex index 9 is out of range (the file has 4)"},
           {"back_too_far.obj", "v 0 0 0\nv 1 0 0\nf 1 2 -3\nv 0 1 0\n",
            ":3: OBJ face vertex '-3': vertex index -3 counts back past the first vertex (2 before this line)"},
           {"texture_out_of_range.obj", tetrahedron + "vt 0 0\nf 1/2 2/1 3/1\n",
            ":6: OBJ face vertex '1/2': texture coordinate index 2 is out of range (the file has 1)"},
           {"normal_out_of_range.obj", tetrahedron + "vn 0 0 1\nf 1//1 2//2 3//1\n",
            ":6: OBJ face vertex '2//2': normal index 2 is out of range (the file has 1)"},
           {"four_parts.obj", tetrahedron + "f 1/1/1/1 2 3\n",
            ":5: OBJ face vertex '1/1/1/1': expected v, v/vt, v//vn or v/vt/vn (vertex, texture coordinate and normal "
            "indices; Assimp's OBJ reader takes no comment on a face line)"},
           {"face_comment.obj", tetrahedron + "f 1 2 3 # the base\n",
            ":5: OBJ face vertex '#': a comment on a face line, which Assimp's OBJ reader refuses (expected it on a "
            "line of its own)"},
           {"after_joined_lines.obj", "v 0 0 \\\n0\nv 1 0 0\nv 0 1 0\nf 1 2 \\\n3\nf 1 2 4\n",
            ":7: OBJ face vertex '4': vertex index 4 is out of range (the file has 3)"}}) {
    const std::string path = OutPath(name);
    WriteFileAtomically(path, text);
    EXPECT_EQ(ImportMeshError(path), path + expected) << name;
  }
}

// An OFF header's counts are read where Assimp's OFF parser reads them, so that the check of
// the file's size against them sees what Assimp would allocate for: glued to the keyword,
// after comment lines, with no keyword at all, after 64 KB of comments, and past 2^32
// (Assimp takes them modulo 2^32). A fuzzer's find: "OFF" then 69 digits made Assimp
// allocate 28 GB, as the check read the counts from the next line.
TEST(ImportMesh, OffHeaderCountsAreCheckedWhereAssimpReadsThem) {
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::string comments(70 * 1024, '#');
  for (const auto& [name, header] : {std::pair<std::string, std::string>{"glued.off", "OFF4 4 0\n"},
                                     {"commented.off", "# made by hand\nOFF\n# counts next\n4 4 0\n"},
                                     {"no_keyword.off", "5 4 0\n1 1 1\n"},  // not "4 ...": Assimp takes a 4 as 4OFF's
                                     {"long_comment.off", comments + "\nOFF\n4 4 0\n"}}) {
    const std::string path = OutPath(name);
    WriteFileAtomically(path, header + body);
    EXPECT_EQ(ImportMesh(path).num_triangles(), 4u) << name;
  }
  const std::string digits(69, '2');  // 2386092942 modulo 2^32
  for (const auto& [name, header, declared] :
       {std::tuple<std::string, std::string, std::string>{"glued_absurd.off", "OFF" + digits + "\n4 4 0\n",
                                                          "2386092942 vertices and 4 faces"},
        {"commented_absurd.off", "# made by hand\nOFF\n# counts next\n3000000000 4 0\n", "3000000000 vertices and 4 faces"},
        {"no_keyword_absurd.off", "5 3000000000 0\n", "5 vertices and 3000000000 faces"},
        {"long_comment_absurd.off", comments + "\nOFF 3000000000 4 0\n", "3000000000 vertices and 4 faces"}}) {
    const std::string path = OutPath(name);
    WriteFileAtomically(path, header + body);
    try {
      ImportMesh(path);
      ADD_FAILURE() << "expected an InputError for " << name;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path + ": its header declares " + declared + ", needing at least ", 0), 0u)
          << e.what();
    }
  }
}

// An OFF file's vertex and face lines are checked as Assimp's OFF reader takes them (one
// element per line, blank lines skipped): each must hold what the header makes it read, so
// that nothing is read as 0, clamped or dropped without a word. A fuzzer's find
// (off_faces_wrap_around.off): face lines without indices, then more lines of no face than
// the header's faces, left Assimp a face count above its face array, and its post-processing
// read past the array (valgrind).
TEST(ImportMesh, OffLinesAreCheckedAsAssimpReadsThem) {
  const std::string vertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  const std::string faces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  // Sound files: blank lines, CRLF, what follows a line's values (a comment, a face's colour),
  // a quad, lines after the last face, normals (NOFF) and colours (COFF) per vertex.
  for (const auto& [name, text, triangles] : {
           std::tuple<std::string, std::string, size_t>{"plain.off", "OFF\n4 4 0\n" + vertices + faces, 4},
           {"blank_lines_crlf.off", "OFF\r\n4 4 0\r\n\r\n0 0 0\r\n1 0 0\r\n\n0 1 0\r\n0 0 1\r\n\r\n" + faces, 4},
           {"after_values.off", "OFF\n4 4 0\n0 0 0 # apex\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1 255 0 0\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
                                "# the end\nanything\n", 4},
           {"quad.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n4 3 2 1 0\n", 4},
           {"normals.off", "NOFF\n4 4 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n0 0 1 0 0 1\n" + faces, 4},
           {"colours.off", "COFF\n4 4 0\n0 0 0 255 0 0 255\n1 0 0 0.5 0.5 0.5 1\n0 1 0 1 1 1 1\n0 0 1 0 0 0 1\n" + faces, 4}}) {
    const std::string path = OutPath(name);
    WriteFileAtomically(path, text);
    EXPECT_EQ(ImportMesh(path).num_triangles(), triangles) << name;
  }
  const std::string long_line = "0 0 0" + std::string(5000, ' ') + "\n";
  for (const auto& [name, text, expected] : {
           std::tuple<std::string, std::string, std::string>{
               "face_short.off", "OFF\n4 4 0\n" + vertices + "3 0 2 1\n5 0\n3 0 3 2\n3 1 2 3\n",
               ":8: OFF face 1 lists 1 of its 5 vertex indices"},
           {"face_fraction.off", "OFF\n4 4 0\n" + vertices + "3 0 2 1\n3 0 0.625 3\n3 0 3 2\n3 1 2 3\n",
            ":8: OFF face 1: '0.625' is not a vertex index"},
           {"face_negative.off", "OFF\n4 4 0\n" + vertices + "3 0 2 1\n3 0 -1 3\n3 0 3 2\n3 1 2 3\n",
            ":8: OFF face 1: '-1' is not a vertex index"},
           {"face_zero.off", "OFF\n4 4 0\n" + vertices + "3 0 2 1\n0\n3 0 3 2\n3 1 2 3\n",
            ":8: OFF face 1 has 0 vertices; Assimp's OFF reader takes faces of 1 to 9"},
           {"face_ten.off", "OFF\n4 4 0\n" + vertices + "10 0 1 2 3 0 1 2 3 0 1\n" + faces,
            ":7: OFF face 0 has 10 vertices; Assimp's OFF reader takes faces of 1 to 9"},
           {"face_out_of_range.off", "OFF\n4 4 0\n" + vertices + "3 0 2 4\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
            ":7: OFF face 0: vertex index 4 is out of range (4 vertices)"},
           {"face_text.off", "OFF\n4 4 0\n" + vertices + "3 0 2 1\nproperty\x1b float\n3 0 3 2\n3 1 2 3\n",
            ":8: OFF face 1: expected its number of vertices, found 'property\\x1b'"},
           {"no_edge_count.off", "OFF\n4 4\n" + vertices + faces,
            ":3: OFF vertex 0 has 2 numbers, expected 3 (if the header has no edge count, Assimp took this vertex's "
            "first number for it: add one, \"V F 0\")"},
           {"vertex_text.off", "OFF\n4 4 0\n0 0 0\n1 x 0\n0 1 0\n0 0 1\n" + faces, ":4: OFF vertex 1: 'x' is not a number"},
           {"normal_missing.off", "NOFF\n4 4 0\n0 0 0 0 0 1\n1 0 0\n0 1 0 0 0 1\n0 0 1 0 0 1\n" + faces,
            ":4: OFF vertex 1 has 3 numbers, expected 6"},
           {"colour_short.off", "COFF\n4 4 0\n0 0 0 255 0 0 255\n1 0 0 0.5 0.5 0.5\n0 1 0 1 1 1 1\n0 0 1 0 0 0 1\n" + faces,
            ":4: OFF vertex 1 has 6 numbers, expected 7"},
           {"comment_among_vertices.off", "OFF\n4 4 0\n0 0 0\n# the base\n1 0 0\n0 1 0\n0 0 1\n" + faces,
            ":4: OFF vertex 1: '#' is not a number"},
           {"long_line.off", "OFF\n4 4 0\n" + long_line + "1 0 0\n0 1 0\n0 0 1\n" + faces,
            ":3: OFF line of 5005 characters, more than the 4095 Assimp's OFF reader takes"},
           {"faces_missing.off", "OFF\n4 4 0\n0 0 0 # long enough for its header's counts\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n",
            ": its header declares 4 faces, but the file ends after 2 face lines"},
           {"nul_in_faces.off", "OFF\n4 4 0\n" + vertices + "3 0 2 1\n3 0 1 3\n" + std::string(1, '\0') + "3 0 3 2\n3 1 2 3\n",
            ": its header declares 4 faces, but the file ends after 2 face lines"}}) {
    const std::string path = OutPath(name);
    WriteFileAtomically(path, text);
    EXPECT_EQ(ImportMeshError(path), path + expected) << name;
  }
  const std::string found = std::string(SL_SOURCE_DIR) + "/tests/data/broken/off_faces_wrap_around.off";
  EXPECT_EQ(ImportMeshError(found), found + ":6: OFF face 0 lists 0 of its 3 vertex indices");
}

// Assimp reads an ASCII PLY one element per line, so its data is checked that way: a line
// with more or fewer numbers than the element's properties, or a blank line among the
// elements, is an error naming the line. A fuzzer's find (face_list_across_lines.ply): a
// face line "1 0 1 2" then "0" left Assimp an empty face, which aborted the process in its
// triangulation, while the check, reading numbers across lines, saw two faces of one index.
TEST(ImportMesh, AsciiPlyIsCheckedOneElementPerLine) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n";  // 9 lines
  const std::string vertices = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
  const std::string fine = OutPath("trailing_blank_lines.ply");
  WriteFileAtomically(fine, header + vertices + "3 0 1 2\n3 0 2 3\n\n\n");
  EXPECT_EQ(ImportMesh(fine).num_triangles(), 2u);
  const std::string corpus = std::string(SL_SOURCE_DIR) + "/tests/data/broken/face_list_across_lines.ply";
  for (const auto& [path, message] :
       {std::pair<std::string, std::string>{corpus, "ASCII PLY line 13: element 'face' 0 has more numbers than its "
                                                    "properties (one element per line)"},
        {OutPath("face_across_lines.ply"), "ASCII PLY line 14: element 'face' 0 has fewer numbers than its "
                                           "properties (one element per line)"},
        {OutPath("blank_line.ply"), "ASCII PLY line 12: element 'vertex' 2 has fewer numbers than its properties "
                                    "(one element per line)"}}) {
    if (path == OutPath("face_across_lines.ply")) WriteFileAtomically(path, header + vertices + "3 0 1\n2\n3 0 2 3\n");
    if (path == OutPath("blank_line.ply")) {
      WriteFileAtomically(path, header + "0 0 0\n1 0 0\n\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
    }
    try {
      ImportMesh(path);
      ADD_FAILURE() << "expected an InputError for " << path;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), path + ": " + message);
    }
  }
}

// A binary glTF's declared JSON content must lie within the file, whatever the file's name:
// Assimp allocated what the header declared at each probe of the file (a fuzzer's find,
// absurd_json_chunk.glb: 1199 bytes declaring 2 GB took 9 s and 2 GB of memory to refuse).
TEST(ImportMesh, BinaryGltfContentMustLieWithinTheFile) {
  const std::string corpus = std::string(SL_SOURCE_DIR) + "/tests/data/broken/absurd_json_chunk.glb";
  const std::string renamed = OutPath("absurd_json_chunk.obj");
  std::filesystem::copy_file(corpus, renamed, std::filesystem::copy_options::overwrite_existing);
  for (const std::string& path : {corpus, renamed}) {
    try {
      ImportMesh(path);
      ADD_FAILURE() << "expected an InputError for " << path;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), path + ": binary glTF 2 header declares 2080375552 bytes of JSON content, "
                                              "but the file has 1199 bytes (truncated or absurd length)");
    }
  }
  // A sound GLB cut short after its header's JSON chunk length.
  const std::string valid = std::string(SL_SOURCE_DIR) + "/tests/data/valid/tetrahedron.glb";
  EXPECT_EQ(ImportMesh(valid).num_triangles(), 4u);
  const std::string bytes = ReadFileToString(valid);
  const std::string truncated = OutPath("truncated.glb");
  WriteFileAtomically(truncated, bytes.substr(0, 100));
  try {
    ImportMesh(truncated);
    ADD_FAILURE() << "expected an InputError for " << truncated;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(truncated + ": binary glTF 2 header declares ", 0), 0u) << e.what();
  }
}

// A face without vertex indices aborted the process in Assimp's triangulation (an assertion
// Debian's build keeps; another fuzzer find): the header checks refuse it, ASCII and binary.
TEST(ImportMesh, PlyFaceWithoutIndicesIsAnError) {
  const std::string dir = std::string(SL_SOURCE_DIR) + "/tests/data/broken/";
  for (const auto& [name, face] : {std::pair{"empty_face_ascii.ply", 1}, {"empty_face_binary.ply", 0}}) {
    try {
      ImportMesh(dir + name);
      ADD_FAILURE() << "expected an InputError for " << name;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), dir + name + ": PLY face " + std::to_string(face) + " has no vertex indices");
    }
  }
}

// The same unit tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1), its faces outward, written in
// every format ImportMesh reads by a program other than ours (tests/data/valid/make_tetrahedra.py,
// Python's standard library): each reader keeps the triangles, the positions and the
// winding (signed volume +1/6, which RepairMesh then leaves as it is), and where the format
// has texture coordinates, each vertex's, with v = 0 at the image's bottom whatever the
// file's convention (glTF counts v from the top). Each comes in z up and in metres by default,
// from the frame its format or the file declares: the glTF files are y up, as glTF has it; the
// Collada files Z_UP in metres (as SketchUp and Blender write them) and Y_UP in centimetres;
// 3DS z up, as 3ds Max writes it; the FBX files declare Maya's frame (y up, centimetres;
// binary) and 3ds Max's (z up; ASCII).
TEST(ImportMesh, ReadsTheSameTetrahedronInEveryFormat) {
  const std::filesystem::path dir = std::filesystem::path(SL_SOURCE_DIR) / "tests/data/valid";
  const Vec3f positions[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const Vec2f uvs[4] = {{0.125f, 0.25f}, {0.875f, 0.25f}, {0.125f, 0.75f}, {0.5f, 0.625f}};
  for (const char* name : {"tetrahedron_ascii.ply", "tetrahedron_binary.ply", "tetrahedron.obj",
                           "tetrahedron_ascii.stl", "tetrahedron_binary.stl", "tetrahedron.off",
                           "tetrahedron.gltf", "tetrahedron.glb", "tetrahedron_z_up.dae", "tetrahedron_y_up_cm.dae",
                           "tetrahedron.3ds", "tetrahedron_ascii.fbx", "tetrahedron_binary.fbx"}) {
    SCOPED_TRACE(name);
    MeshImportReport import;
    TriangleMesh mesh = ImportMesh((dir / name).string(), {}, &import);
    ASSERT_EQ(mesh.num_triangles(), 4u);
    const std::string ext = std::filesystem::path(name).extension().string();
    ASSERT_EQ(mesh.has_uvs(), ext != ".stl" && ext != ".off");
    const char* frame = ext == ".gltf" || ext == ".glb" ? "+y up, +z to the front, metres (the format's convention)"
                        : ext == ".dae" || ext == ".3ds"
                            ? "+y up, +z to the front, metres (as Assimp's reader returns every file of its format)"
                        : ext == ".fbx" ? (std::string(name) == "tetrahedron_binary.fbx"
                                               ? "+y up, +z to the front, centimetres (the file's GlobalSettings)"
                                               : "+z up, -y to the front, metres (the file's GlobalSettings)")
                                        : "+z up, -y to the front, metres (the format's convention)";
    EXPECT_EQ(DescribeFrame(import), frame);
    for (size_t v = 0; v < mesh.num_vertices() && mesh.has_uvs(); ++v) {
      const int k = int(std::find_if(positions, positions + 4,
                                     [&](const Vec3f& p) { return (p - mesh.positions[v]).norm() < 1e-6f; }) -
                        positions);
      ASSERT_LT(k, 4) << "vertex " << v;
      EXPECT_LT((mesh.uvs[v] - uvs[k]).norm(), 1e-6f) << "vertex " << v << ": " << mesh.uvs[v].transpose();
    }
    EXPECT_NEAR(SignedVolume(mesh), 1.0 / 6.0, 1e-7);
    EXPECT_NEAR(mesh.SurfaceArea(), 1.5 + std::sqrt(3.0) / 2.0, 1e-6);
    EXPECT_LT(mesh.Bounds().min().norm(), 1e-7);
    EXPECT_LT((mesh.Bounds().max() - Vec3d(1, 1, 1)).norm(), 1e-7);
    const MeshTopology topology = AnalyzeTopology(mesh);
    EXPECT_EQ(topology.num_welded_vertices, 4u);
    EXPECT_EQ(topology.num_closed_components, 1u);
    EXPECT_EQ(topology.num_boundary_edges, 0u);
    const MeshRepairReport report = RepairMesh(&mesh);
    EXPECT_EQ(report.flipped_triangles, 0u);
    EXPECT_EQ(report.closed_components_turned_outward, 0u);
  }
}

// MeshImporterFor predicts the importer Assimp picks, checked against the one Assimp itself
// records having used ("importerIndex"): for sound files under their own names and under
// names that send Assimp to the content (another format's extension, one that two importers
// list, none Assimp knows). Only files that Assimp reads safely are read here. A 3DS file
// reaches its reader only under its own extension (ContentDetectionStaysWithTheCheckedFormats
// below), so it is compared only there.
TEST(MeshImporterFor, IsTheImporterAssimpChooses) {
  const std::filesystem::path dir = std::filesystem::path(SL_SOURCE_DIR) / "tests/data/valid";
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".py") continue;
    const std::string content = ReadFileToString(entry.path().string());
    const bool by_content = entry.path().extension() != ".3ds";
    for (const std::string& ext : {entry.path().extension().string(), std::string(".gltf"), std::string(".glb"),
                                   std::string(".stl"), std::string(".dat"), std::string(".mesh.xml")}) {
      if (!by_content && ext != entry.path().extension().string()) continue;
      const std::string path = OutPath(entry.path().filename().string() + "_as" + ext);
      WriteFileAtomically(path, content);
      SCOPED_TRACE(path);
      const std::string predicted = MeshImporterFor(path);
      Assimp::Importer importer;
      importer.ReadFile(path, 0);
      const int index = importer.GetPropertyInteger("importerIndex", -1);
      const std::string used = index >= 0 ? importer.GetImporterInfo(index)->mName : "";
      EXPECT_EQ(predicted, used);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 12 * 6 + 1);
}

// Where a file's extension names several importers that all refuse its content (.gltf: glTF 1
// and 2) or none, Assimp offers it to every importer by content; a fuzzer's file named .gltf
// whose text held "indexarray" went to the OpenGEX reader, which read past its buffer. Such a
// file now goes only to the formats ImportMesh checks; under its own extension (one importer)
// the same file still goes to OpenGEX, and a PLY under another name still reads as a PLY.
TEST(MeshImporterFor, ContentDetectionStaysWithTheCheckedFormats) {
  const std::string found = std::string(SL_SOURCE_DIR) + "/tests/data/broken/opengex_text_named_gltf.gltf";
  EXPECT_EQ(MeshImporterFor(found), "");
  EXPECT_EQ(ImportMeshError(found),
            found + ": cannot read mesh: no importer reads it, by its extension '.gltf' or its content; expected a "
                    "mesh (.ply, .obj, .stl, .off, .gltf, .glb, .fbx, .dae, .3ds or another format Assimp reads)");
  const std::string named = OutPath("opengex_text.ogex");
  WriteFileAtomically(named, ReadFileToString(found));
  EXPECT_EQ(MeshImporterFor(named), "Open Game Engine Exchange");  // not read: the reader overruns on it
  const std::string ply = std::string(SL_SOURCE_DIR) + "/tests/data/valid/tetrahedron_ascii.ply";
  for (const char* ext : {".gltf", ".glb", ".dat"}) {
    const std::string path = OutPath(std::string("tetrahedron_ply_as") + ext);
    WriteFileAtomically(path, ReadFileToString(ply));
    EXPECT_EQ(MeshImporterFor(path), "Stanford Polygon Library (PLY) Importer") << ext;
    EXPECT_EQ(ImportMesh(path).num_triangles(), 4u) << ext;
  }
}

// A pipe named like a mesh is refused before anything opens it (the read would wait for a
// writer that never comes).
TEST(ImportMesh, APipeIsNotAMesh) {
  const std::string fifo = OutPath("pipe.obj");
  std::filesystem::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(ImportMeshError(fifo), fifo + ": is not a regular file (a pipe, device or socket), expected a mesh file");
}

// The child process reading the file is stopped at the time limit (isolated_read_test.cc has
// readers that never finish); the automatic limit grows with the file.
TEST(ImportMesh, AReadPastItsTimeLimitIsAnErrorNamingTheReader) {
  const std::string path = std::string(SL_SOURCE_DIR) + "/tests/data/valid/tetrahedron.obj";
  MeshImportOptions options;
  options.reader_time_limit_s = 1e-6;  // a fork alone takes longer
  try {
    ImportMesh(path, options);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot read mesh: Assimp's reader (Wavefront Object Importer) did not "
                                            "finish within 1e-06 s and was stopped; the file is broken (the reader "
                                            "caught in a loop) or too large to read in that time");
  }
  options.reader_time_limit_s = -1;
  EXPECT_THROW(ImportMesh(path, options), InputError);
  options.reader_time_limit_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ImportMesh(path, options), InputError);
  options.reader_time_limit_s = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ImportMesh(path, options).num_triangles(), 4u);
  EXPECT_EQ(ReaderTimeLimit(0), 60.0);
  EXPECT_EQ(ReaderTimeLimit(20'700'000), 101.4);
}

// Assimp's reader runs in a child process (isolated_read_test.cc has the crashes): the mesh
// and the errors that come back from the child equal those of a read in the caller.
TEST(ImportMesh, AReadInAChildProcessEqualsOneInTheCaller) {
  std::vector<std::string> paths;
  for (const char* dir : {"/tests/data/valid", "/fuzz/seeds"}) {
    for (const auto& entry : std::filesystem::directory_iterator(std::string(SL_SOURCE_DIR) + dir)) {
      if (entry.path().extension() != ".py") paths.push_back(entry.path().string());
    }
  }
  paths.push_back(std::string(SL_SHARED_DATA_DIR) + "/taj/tajmahal.stl");
  ASSERT_EQ(paths.size(), 17u);
  MeshImportOptions in_caller;
  in_caller.isolate_reader = false;
  for (const std::string& path : paths) {
    SCOPED_TRACE(path);
    const TriangleMesh isolated = ImportMesh(path), direct = ImportMesh(path, in_caller);
    ASSERT_GT(isolated.num_triangles(), 3u);
    ExpectSameMesh(isolated, direct);
  }
  // An error the reader's conversion throws in the child arrives whole.
  const std::string nan = std::string(SL_SOURCE_DIR) + "/tests/data/broken/nan.obj";
  try {
    ImportMesh(nan, in_caller);
    FAIL() << "expected an InputError";
  } catch (const InputError& direct) {
    try {
      ImportMesh(nan);
      FAIL() << "expected an InputError";
    } catch (const InputError& isolated) {
      EXPECT_EQ(isolated.location(), direct.location());
      EXPECT_EQ(isolated.message(), direct.message());
      EXPECT_EQ(std::string(isolated.what()), nan + ": vertex 2 has a non-finite coordinate");
    }
  }
}

// ASCII STL files are walked as Assimp's STL reader walks them (mesh_io.cc, CheckAsciiStl).
// Each broken case was tried on Assimp alone: it dropped the vertices past a facet's third,
// outside a facet, after a NUL byte or after an endsolid line, read "1.5x" as 1.5, skipped a
// fourth number, or refused the file without naming a line.
TEST(ImportMesh, StlFacetsAreCheckedAsAssimpReadsThem) {
  const auto facet = [](const std::string& z) {
    return "facet normal 0 0 1\n outer loop\n  vertex 0 0 " + z + "\n  vertex 1 0 " + z + "\n  vertex 0 1 " + z +
           "\n endloop\nendfacet\n";
  };
  std::string blender = "solid Exported from Blender-3.4.1\n" + facet("0") + "endsolid Exported from Blender-3.4.1\n";
  for (size_t at = 0; (at = blender.find("\n", at)) != std::string::npos; at += 2) blender.replace(at, 1, "\r\n");
  blender.replace(blender.find("  vertex"), 2, "\t\t");
  // A binary file whose 80-byte header begins with "solid", as some exporters write: binary by
  // its size (84 + 50 per facet).
  std::string binary = "solid written by a CAD tool";
  binary.resize(80, ' ');
  const uint32_t one = 1;
  binary.append(reinterpret_cast<const char*>(&one), 4);
  const float triangle[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
  binary.append(reinterpret_cast<const char*>(triangle), sizeof(triangle));
  binary.append(2, '\0');
  ASSERT_EQ(binary.size(), 134u);
  for (const auto& [name, text, triangles] :
       {std::tuple<std::string, std::string, size_t>{"blender.stl", blender, 1},
        {"two_solids.stl", "solid a\n" + facet("0") + "endsolid a\nsolid b\n" + facet("1") + "endsolid b\n", 2},
        {"no_endsolid.stl", "  solid\n" + facet("0") + facet("1"), 2},
        {"binary_solid_header.stl", binary, 1}}) {
    const std::string path = OutPath(name);
    WriteFileAtomically(path, text);
    EXPECT_EQ(ImportMesh(path).num_triangles(), triangles) << name;
  }
  const std::string quad = "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 1 1 0\n"
                           "  vertex 0 1 0\n endloop\nendfacet\n";
  const std::string two = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\n";
  for (const auto& [name, text, expected] : {
           std::tuple<std::string, std::string, std::string>{
               "quad.stl", "solid q\n" + facet("1") + quad + "endsolid q\n",
               ":14: STL vertex 4 of the facet of line 9; a facet is a triangle (3 vertices), and Assimp's STL reader "
               "would drop this one and those after it"},
           {"two_vertices.stl", "solid t\n" + two + two + two + "endsolid t\n",
            ":2: STL facet of 2 vertices, expected 3 (a facet is a triangle: Assimp's STL reader would take the later "
            "file's vertices into the wrong triangles)"},
           {"outside.stl", "solid o\nvertex 5 5 5\n" + facet("0") + "endsolid o\n",
            ":2: STL vertex outside a facet (expected it between 'facet' and 'endfacet'; Assimp's STL reader would "
            "drop it)"},
           {"two_numbers.stl", "solid n\n" + facet("0").replace(facet("0").find("0 0 0"), 5, "0 0") + "endsolid\n",
            ":4: STL vertex has 2 numbers on its line, expected 3"},
           {"four_numbers.stl", "solid n\n" + facet("0").replace(facet("0").find("0 0 0"), 5, "0 0 0 7") + "endsolid\n",
            ":4: STL vertex of more than 3 numbers (Assimp's STL reader would skip the rest)"},
           {"word.stl", "solid n\n" + facet("1.5x") + "endsolid n\n", ":4: STL vertex: '1.5x' is not a number"},
           {"no_normal.stl", "solid n\nfacet\n" + facet("0").substr(facet("0").find('\n') + 1) + "endsolid n\n",
            ":2: STL facet without 'normal' and its three numbers after it"},
           {"after_endsolid.stl", "solid a\n" + facet("0") + "endsolid a\n" + facet("1"),
            ":10: 'facet' after 'endsolid', expected the end of the file or another 'solid' (Assimp's STL reader "
            "ignores the rest of the file)"},
           {"nul.stl", "solid a\n" + facet("0") + std::string(1, '\0') + facet("1") + "endsolid a\n",
            ":9: a NUL byte in what Assimp reads as an ASCII STL file (it begins with \"solid\", and its size is not "
            "that of a binary STL with the facet count at byte 80); Assimp's STL reader stops there. A binary STL "
            "whose header begins with \"solid\", cut short or padded?"}}) {
    const std::string path = OutPath(name);
    WriteFileAtomically(path, text);
    EXPECT_EQ(ImportMeshError(path), path + expected) << name;
  }
}

// glTF 2 files, text and binary, are checked where Assimp's glTF reader reads without an error
// what it cannot read right (mesh_io.cc, CheckGltfJson): both cases tried on Assimp alone gave
// a mesh, with overlapping positions or texture coordinates read past their accessor.
TEST(ImportMesh, GltfAccessorsAreCheckedBeforeAssimpReads) {
  const std::string valid = std::string(SL_SOURCE_DIR) + "/tests/data/valid/";
  const nlohmann::json gltf = nlohmann::json::parse(ReadFileToString(valid + "tetrahedron.gltf"));
  // A GLB of `json` and the valid file's binary chunk (the header's lengths and padding redone).
  const std::string glb = ReadFileToString(valid + "tetrahedron.glb");
  uint32_t json_length = 0;
  std::memcpy(&json_length, glb.data() + 12, 4);
  const std::string binary_chunk = glb.substr(20 + json_length);
  const auto glb_of = [&](const nlohmann::json& json) {
    std::string chunk = json.dump();
    chunk.resize((chunk.size() + 3) / 4 * 4, ' ');
    const uint32_t words[5] = {0x46546C67, 2, static_cast<uint32_t>(20 + chunk.size() + binary_chunk.size()),
                               static_cast<uint32_t>(chunk.size()), 0x4E4F534A};
    return std::string(reinterpret_cast<const char*>(words), sizeof(words)) + chunk + binary_chunk;
  };
  const nlohmann::json glb_json = nlohmann::json::parse(glb.substr(20, json_length));
  WriteFileAtomically(OutPath("repacked.glb"), glb_of(glb_json));
  EXPECT_EQ(ImportMesh(OutPath("repacked.glb")).num_triangles(), 4u);
  nlohmann::json strided = gltf, short_uvs = gltf, glb_strided = glb_json;
  strided["bufferViews"][0]["byteStride"] = 4;
  glb_strided["bufferViews"][0]["byteStride"] = 8;
  short_uvs["accessors"][2]["count"] = 2;
  nlohmann::json wide_stride = gltf;  // a stride above the elements' size is sound
  wide_stride["bufferViews"][0]["byteStride"] = 12;
  WriteFileAtomically(OutPath("wide_stride.gltf"), wide_stride.dump());
  EXPECT_EQ(ImportMesh(OutPath("wide_stride.gltf")).num_triangles(), 4u);
  for (const auto& [name, text, expected] : {
           std::tuple<std::string, std::string, std::string>{
               "strided.gltf", strided.dump(),
               ": at /bufferViews/0/byteStride: byteStride 4 is less than the 12 bytes of accessor 0's elements "
               "(VEC3 of component type 5126); Assimp's glTF reader would read them overlapping"},
           {"strided.glb", glb_of(glb_strided),
            ": at /bufferViews/0/byteStride: byteStride 8 is less than the 12 bytes of accessor 0's elements (VEC3 "
            "of component type 5126); Assimp's glTF reader would read them overlapping"},
           {"short_uvs.gltf", short_uvs.dump(),
            ": at /meshes/0/primitives/0/attributes/TEXCOORD_0: its accessor 2 has 2 elements, POSITION's accessor "
            "0 has 4: a primitive's attributes have one element per vertex (Assimp's glTF reader would read past "
            "the shorter one)"}}) {
    const std::string path = OutPath(name);
    WriteFileAtomically(path, text);
    EXPECT_EQ(ImportMeshError(path), path + expected) << name;
  }
}

// Collada arrays are checked before Assimp reads them. Fuzzer finds, both files kept: a
// float_array without its count made Assimp 5.2 dereference a null pointer (the CLI died of
// SIGSEGV), one whose count read as 3 for 36 values made its accessors read past the array
// (valgrind), the mesh's coordinates taken from other memory (4.6e27).
TEST(ImportMesh, ColladaArraysAndPrimitivesAreCheckedBeforeAssimpReads) {
  const std::string seed = ReadFileToString(std::string(SL_SOURCE_DIR) + "/fuzz/seeds/tetrahedron.dae");
  EXPECT_EQ(ImportMesh(std::string(SL_SOURCE_DIR) + "/fuzz/seeds/tetrahedron.dae").num_triangles(), 4u);
  const auto edited = [&](const std::string& from, const std::string& to) {
    std::string text = seed;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? text : text.replace(at, from.size(), to);
  };
  // An array's values may run over several lines, tabs and CRLF among the blanks.
  const std::string wrapped = OutPath("wrapped.dae");
  WriteFileAtomically(wrapped, edited("> 0 0 0 0 1 0 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 0 0 1 0 1 0 1 0 0 0 1 0 0 0 1 <",
                                      ">\n0 0 0\t0 1 0\r\n1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 0 0 1 0 1 0 1 0 0 0 1 0 0 0 1\n<"));
  EXPECT_EQ(ImportMesh(wrapped).num_triangles(), 4u);
  const std::string positions = "<float_array id=\"defaultobject_1-positions-array\" count=\"36\">";
  for (const auto& [name, text, expected] : {
           std::tuple<std::string, std::string, std::string>{
               "fewer.dae",
               edited(positions, "<float_array id=\"defaultobject_1-positions-array\" count=\"30\">"),
               ":58: Collada float_array with count \"30\" holds 36 values (expected its count to be the number of "
               "its values)"},
           {"accessor_past.dae", edited("<accessor count=\"12\" offset=\"0\" source=\"#defaultobject_1-positions-array\" stride=\"3\">",
                                        "<accessor count=\"13\" offset=\"0\" source=\"#defaultobject_1-positions-array\" stride=\"3\">"),
            ":60: Collada accessor of 13 entries of 3 from value 0 reads past its source "
            "'defaultobject_1-positions-array', which holds 36 values"},
           {"stride_zero.dae", edited("stride=\"3\"", "stride=\"0\""),
            ":60: Collada accessor's stride 0 is below its 3 params, expected at least one value per param in each "
            "entry"},
           {"not_xml.dae", "<?xml version=\"1.0\"?>\n<COLLADA>\n<asset>\n</COLLADA>\n",
            ":4: Collada: Start-end tags mismatch, expected XML"},
           // A fuzzer's: Assimp read 8 bytes before the index list, then refused an index.
           {"no_vertex_input.dae", edited("semantic=\"VERTEX\"", "semantic=\"VERT2X\""),
            ":79: Collada <polylist> without an input of semantic VERTEX (expected <input semantic=\"VERTEX\" "
            "source=\"#...\" offset=\"...\"/>, the mesh's vertices; without it Assimp's Collada reader reads "
            "outside the file's indices)"},
           // Assimp looped without end on the word, adding a 0 to the indices each time.
           {"word_in_indices.dae", edited("<p>0 1 2 3", "<p>0 1 x 3"),
            ":83: Collada <p> of <polylist> holds 'x', expected whole numbers (indices from 0); Assimp's Collada "
            "reader loops without end on it"},
           {"negative_index.dae", edited("<p>0 1 2 3", "<p>0 -1 2 3"),
            ":83: Collada <p> of <polylist> holds '-1', expected whole numbers (indices from 0); Assimp's Collada "
            "reader takes a negative index as 0"},
           {"no_position_input.dae", edited("semantic=\"POSITION\"", "semantic=\"POSITI0N\""),
            ":76: Collada <vertices> without an input of semantic POSITION (expected <input semantic=\"POSITION\" "
            "source=\"#...\"/>, the positions' source; without it Assimp's Collada reader fails with "
            "\"vector::_M_fill_insert\")"}}) {
    const std::string path = OutPath(name);
    WriteFileAtomically(path, text);
    EXPECT_EQ(ImportMeshError(path), path + expected) << name;
  }
  const std::string dir = std::string(SL_SOURCE_DIR) + "/tests/data/broken/";
  EXPECT_EQ(ImportMeshError(dir + "collada_array_without_count.dae"),
            dir + "collada_array_without_count.dae:58: Collada float_array without its count (expected count=\"N\", "
                  "its number of values)");
  EXPECT_EQ(ImportMeshError(dir + "collada_count_below_its_values.dae"),
            dir + "collada_count_below_its_values.dae:58: Collada float_array with count \"3?\" holds 36 values "
                  "(expected its count to be the number of its values)");
}

// A file no Assimp importer takes, by name or content, says what was expected (Assimp's own
// text names the path a second time and no format).
TEST(ImportMesh, UnknownFormatSaysWhatWasExpected) {
  const std::string path = OutPath("notes.xyz123");
  WriteFileAtomically(path, "these are notes, not a mesh\n");  // longer than AFileTooShortForAMeshIsRefused's
  try {
    ImportMesh(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": cannot read mesh: no importer reads it, by its extension '.xyz123' or its content; "
                     "expected a mesh (.ply, .obj, .stl, .off, .gltf, .glb, .fbx, .dae, .3ds or another "
                     "format Assimp reads)");
  }
}

// Every file in the broken corpus gives an InputError that starts with its path.
// A file too short to hold a triangle in any format is refused before Assimp reads it: on a
// 1-byte .gltf one of its content probes read bytes the file never gave it (valgrind, on a
// fuzz campaign's inputs). The shortest OBJ triangle (31 bytes) still reads.
TEST(ImportMesh, AFileTooShortForAMeshIsRefused) {
  const std::string one = OutPath("one_byte.gltf");
  WriteFileAtomically(one, "A");
  EXPECT_EQ(ImportMeshError(one), one + ": is 1 byte, too short to hold a mesh");
  const std::string shortest = OutPath("shortest.obj");
  WriteFileAtomically(shortest, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3");
  EXPECT_EQ(ImportMesh(shortest).num_triangles(), 1u);
}

TEST(ImportMesh, BrokenCorpusGivesClearErrors) {
  const std::filesystem::path dir = std::filesystem::path(SL_SOURCE_DIR) / "tests/data/broken";
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".stl" && ext != ".obj" && ext != ".ply" && ext != ".off" && ext != ".glb" && ext != ".gltf" &&
        ext != ".dae" && ext != ".fbx") {
      continue;
    }
    const std::string path = entry.path().string();
    try {
      ImportMesh(path);
      ADD_FAILURE() << "expected an InputError for " << path;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
    }
    ++checked;
  }
  EXPECT_GE(checked, 15);
}

}  // namespace
}  // namespace shaderlamps
