#include "shaderlamps/geometry/fbx_check.h"

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "shaderlamps/core/atomic_file.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/geometry/mesh_io.h"
#include "shaderlamps/geometry/triangle_mesh_testing.h"

namespace shaderlamps {
namespace {

using ::testing::HasSubstr;

std::string OutPath(const std::string& name) {
  auto dir = std::filesystem::path(SL_TEST_OUTPUT_DIR) / "fbx_check";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string Write(const std::string& name, const std::string& bytes) {
  const std::string path = OutPath(name);
  WriteFileAtomically(path, bytes);
  return path;
}

// The triangles Assimp 5.2 alone reads from `path` (-1: it refuses the file): the independent
// account of what a file holds, and of what Assimp loses without the check.
int AssimpTriangles(const std::string& path) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate);
  if (scene == nullptr) return -1;
  int triangles = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    for (unsigned f = 0; f < scene->mMeshes[m]->mNumFaces; ++f) triangles += scene->mMeshes[m]->mFaces[f].mNumIndices == 3;
  }
  return triangles;
}

// A unit tetrahedron moved along x: 4 vertices, 4 triangles (the last index of each negated).
struct FbxMesh {
  std::vector<double> vertices;
  std::vector<int32_t> indices{0, 2, -2, 0, 1, -4, 0, 3, -3, 1, 2, -4};
  // Texture coordinates, one per polygon corner through an index (ByPolygonVertex, IndexToDirect).
  std::vector<double> uvs{0, 0, 1, 0, 0, 1, 1, 1};
  std::vector<int32_t> uv_indices{0, 1, 2, 0, 2, 3, 0, 3, 1, 2, 1, 3};
  std::string uv_mapping = "ByPolygonVertex";
  std::string uv_reference = "IndexToDirect";
};

FbxMesh Tetrahedron(double x) {
  FbxMesh mesh;
  mesh.vertices = {x, 0, 0, x + 1, 0, 0, x, 1, 0, x, 0, 1};
  return mesh;
}

template <typename T>
std::string Joined(const std::vector<T>& values) {
  return fmt::format("{}", fmt::join(values, ","));
}

// An ASCII FBX 7.4 file of `meshes`, one Model each, as Assimp's exporter and Blender write them,
// `settings` after its header (none: FBX's default frame, y up in centimetres).
std::string AsciiFbx(const std::vector<FbxMesh>& meshes, const std::string& more_connections = "",
                     const std::string& settings = "") {
  std::string objects, connections;
  for (size_t i = 0; i < meshes.size(); ++i) {
    const FbxMesh& m = meshes[i];
    objects += fmt::format(
        "\tGeometry: {0}, \"Geometry::g{1}\", \"Mesh\" {{\n"
        "\t\tVertices: *{2} {{\n\t\t\ta: {3}\n\t\t}}\n"
        "\t\tPolygonVertexIndex: *{4} {{\n\t\t\ta: {5}\n\t\t}}\n"
        "\t\tLayerElementUV: 0 {{\n\t\t\tMappingInformationType: \"{6}\"\n\t\t\tReferenceInformationType: \"{7}\"\n"
        "\t\t\tUV: *{8} {{\n\t\t\t\ta: {9}\n\t\t\t}}\n\t\t\tUVIndex: *{10} {{\n\t\t\t\ta: {11}\n\t\t\t}}\n\t\t}}\n"
        "\t\tLayer: 0 {{\n\t\t\tLayerElement:  {{\n\t\t\t\tType: \"LayerElementUV\"\n\t\t\t\tTypedIndex: 0\n\t\t\t}}\n"
        "\t\t}}\n\t}}\n"
        "\tModel: {12}, \"Model::m{1}\", \"Mesh\" {{\n\t\tVersion: 232\n\t}}\n",
        100 + i, i, m.vertices.size(), Joined(m.vertices), m.indices.size(), Joined(m.indices), m.uv_mapping,
        m.uv_reference, m.uvs.size(), Joined(m.uvs), m.uv_indices.size(), Joined(m.uv_indices), 200 + i);
    connections += fmt::format("\tC: \"OO\", {}, 0\n\tC: \"OO\", {}, {}\n", 200 + i, 100 + i, 200 + i);
  }
  return "; FBX 7.4.0 project file\n"
         "FBXHeaderExtension:  {\n\tFBXHeaderVersion: 1003\n\tFBXVersion: 7400\n}\n" + settings +
         "Objects:  {\n" + objects + "}\n"
         "Connections:  {\n" + connections + more_connections + "}\n";
}

// A binary FBX file written node by node, as the FBX SDK and Blender write one: records with
// 32-bit words before version 7500 and 64-bit ones from it, arrays raw or zlib-compressed.
class BinaryFbxWriter {
 public:
  using Property = std::variant<int32_t, int64_t, std::string, std::vector<double>, std::vector<int32_t>>;
  struct Node {
    std::string name;
    std::vector<Property> properties;
    std::vector<Node> children;
  };

  BinaryFbxWriter(uint32_t version, bool compress) : version_(version), compress_(compress) {}

  std::string Write(const std::vector<Node>& nodes) const {
    std::string out("Kaydara FBX Binary  \0\x1a\0", 23);
    Append(&out, version_);
    for (const Node& node : nodes) WriteNode(&out, node);
    out += std::string(NullRecordSize(), '\0');
    return out;
  }

 private:
  size_t NullRecordSize() const { return version_ >= 7500 ? 25 : 13; }

  template <typename T>
  static void Append(std::string* out, T value) {
    out->append(reinterpret_cast<const char*>(&value), sizeof(T));
  }

  template <typename T>
  void AppendArray(std::string* out, char type, const std::vector<T>& values) const {
    std::string raw(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
    if (compress_) {
      uLongf length = compressBound(static_cast<uLong>(raw.size()));
      std::string packed(length, '\0');
      compress(reinterpret_cast<Bytef*>(packed.data()), &length, reinterpret_cast<const Bytef*>(raw.data()),
               static_cast<uLong>(raw.size()));
      packed.resize(length);
      raw = packed;
    }
    *out += type;
    Append(out, static_cast<uint32_t>(values.size()));
    Append(out, static_cast<uint32_t>(compress_ ? 1 : 0));
    Append(out, static_cast<uint32_t>(raw.size()));
    *out += raw;
  }

  void WriteNode(std::string* out, const Node& node) const {
    std::string properties;
    for (const Property& p : node.properties) {
      if (const auto* i = std::get_if<int32_t>(&p)) properties += 'I', Append(&properties, *i);
      if (const auto* l = std::get_if<int64_t>(&p)) properties += 'L', Append(&properties, *l);
      if (const auto* s = std::get_if<std::string>(&p)) {
        properties += 'S', Append(&properties, static_cast<uint32_t>(s->size())), properties += *s;
      }
      if (const auto* d = std::get_if<std::vector<double>>(&p)) AppendArray(&properties, 'd', *d);
      if (const auto* a = std::get_if<std::vector<int32_t>>(&p)) AppendArray(&properties, 'i', *a);
    }
    const size_t start = out->size();
    const auto word = [&](uint64_t value) {
      version_ >= 7500 ? Append(out, value) : Append(out, static_cast<uint32_t>(value));
    };
    word(0);  // the end offset, set below
    word(node.properties.size());
    word(properties.size());
    *out += static_cast<char>(node.name.size());
    *out += node.name;
    *out += properties;
    if (!node.children.empty()) {
      for (const Node& child : node.children) WriteNode(out, child);
      *out += std::string(NullRecordSize(), '\0');
    }
    const uint64_t end = out->size();
    std::memcpy(out->data() + start, &end, version_ >= 7500 ? 8 : 4);
  }

  uint32_t version_;
  bool compress_;
};

std::string BinaryFbx(const std::vector<FbxMesh>& meshes, uint32_t version, bool compress) {
  using Node = BinaryFbxWriter::Node;
  Node objects{"Objects", {}, {}}, connections{"Connections", {}, {}};
  for (size_t i = 0; i < meshes.size(); ++i) {
    const FbxMesh& m = meshes[i];
    const int64_t geometry = 100 + int64_t(i), model = 200 + int64_t(i);
    Node uv{"LayerElementUV", {int32_t(0)},
            {{"MappingInformationType", {m.uv_mapping}, {}},
             {"ReferenceInformationType", {m.uv_reference}, {}},
             {"UV", {m.uvs}, {}},
             {"UVIndex", {m.uv_indices}, {}}}};
    Node layer{"Layer", {int32_t(0)}, {{"LayerElement", {}, {{"Type", {std::string("LayerElementUV")}, {}}, {"TypedIndex", {int32_t(0)}, {}}}}}};
    objects.children.push_back({"Geometry", {geometry, fmt::format("g{}", i) + std::string("\0\1Geometry", 10), std::string("Mesh")},
                                {{"Vertices", {m.vertices}, {}}, {"PolygonVertexIndex", {m.indices}, {}}, uv, layer}});
    objects.children.push_back({"Model", {model, fmt::format("m{}", i) + std::string("\0\1Model", 7), std::string("Mesh")},
                                {{"Version", {int32_t(232)}, {}}}});
    connections.children.push_back({"C", {std::string("OO"), model, int64_t(0)}, {}});
    connections.children.push_back({"C", {std::string("OO"), geometry, model}, {}});
  }
  const Node header{"FBXHeaderExtension", {}, {{"FBXHeaderVersion", {int32_t(1003)}, {}}, {"FBXVersion", {int32_t(version)}, {}}}};
  return BinaryFbxWriter(version, compress).Write({header, objects, connections});
}

// What the check takes, Assimp reads: two meshes in ASCII, in binary with raw and with
// compressed arrays, in 32- and 64-bit records; numbers of up to 31 characters.
TEST(CheckFbx, SoundFilesAreReadWhole) {
  FbxMesh second = Tetrahedron(2);
  second.vertices[3] = 3.00000000000000000000000000000;
  const std::vector<FbxMesh> meshes{Tetrahedron(0), second};
  std::string ascii = AsciiFbx(meshes);
  // 31 characters, the longest number Assimp reads whole
  const std::string longest = "1.00000000000000000000000000000";
  ASSERT_EQ(longest.size(), 31u);
  ascii.replace(ascii.find("a: 0,0,0,1,0,0"), 14, "a: 0,0,0," + longest + ",0,0");
  const std::string files[] = {
      Write("two.fbx", ascii),
      Write("two_binary_7400.fbx", BinaryFbx(meshes, 7400, false)),
      Write("two_binary_7400_zlib.fbx", BinaryFbx(meshes, 7400, true)),
      Write("two_binary_7500_zlib.fbx", BinaryFbx(meshes, 7500, true)),
  };
  for (const std::string& path : files) {
    EXPECT_NO_THROW(CheckFbx(path, ReadFileToString(path))) << path;
    EXPECT_EQ(AssimpTriangles(path), 8) << path;
    const TriangleMesh mesh = ImportMesh(path);
    EXPECT_EQ(mesh.num_triangles(), 8u) << path;
    EXPECT_TRUE(mesh.has_uvs()) << path;
    EXPECT_FLOAT_EQ(mesh.Bounds().max().x(), 0.03f) << path;  // no GlobalSettings: centimetres
  }
  // Files older than FBX 7.1 are Assimp's to refuse.
  std::string old = AsciiFbx(meshes);
  old.replace(old.find("FBXVersion: 7400"), 16, "FBXVersion: 6100");
  const std::string old_path = Write("old.fbx", old);
  EXPECT_NO_THROW(CheckFbx(old_path, old));
  EXPECT_THAT(ImportMeshError(old_path), HasSubstr("unsupported, old format version"));
}

// Each of these lost a mesh, or a part of it, without an error in Assimp alone (its count of
// triangles says how many it kept of 8); the check names the line.
TEST(CheckFbx, WhatAssimpWouldDropIsAnErrorNamingTheLine) {
  struct Case {
    const char* name;
    std::function<void(FbxMesh*)> edit;
    int assimp_triangles;
    std::string error;
  };
  const std::string g1 = "Geometry 101 ('g1')";
  const std::vector<Case> cases = {
      {"open_last_polygon", [](FbxMesh* m) { m->indices.back() = 3; }, 7,
       "FBX line 38: " + g1 + "'s PolygonVertexIndex does not close its last polygon: its last entry 3 is not negative "
       "(a polygon's last index i is written -(i + 1)); Assimp's reader would drop that polygon"},
      {"index_past_vertices", [](FbxMesh* m) { m->indices[10] = 9; }, 4,
       "FBX line 38: " + g1 + "'s PolygonVertexIndex entry 10 (9) refers to vertex 9, past its 4 vertices"},
      {"vertices_not_triples", [](FbxMesh* m) { m->vertices.push_back(5); }, 4,
       "FBX line 35: " + g1 + "'s Vertices holds 13 numbers, not a whole number of 3-vectors"},
      {"uv_index_count", [](FbxMesh* m) { m->uv_indices.pop_back(); }, 8,  // kept, without texture coordinates
       "FBX line 47: " + g1 + "'s LayerElementUV 0 maps ByPolygonVertex, IndexToDirect: its UVIndex holds 11 indices, "
       "expected one per polygon corner (12)"},
      {"uv_index_past_uvs", [](FbxMesh* m) { m->uv_indices[5] = 4; }, 4,
       "FBX line 47: " + g1 + "'s LayerElementUV 0's UVIndex entry 5 (4) is outside its 4 values of UV"},
      {"uv_by_vertex_count", [](FbxMesh* m) { m->uv_mapping = "ByVertice", m->uv_reference = "Direct", m->uvs.resize(10); }, 8,
       "FBX line 44: " + g1 + "'s LayerElementUV 0 maps ByVertice, Direct: its UV holds 5 values, expected one per "
       "vertex (4)"},
  };
  for (const Case& c : cases) {
    FbxMesh broken = Tetrahedron(2);
    c.edit(&broken);
    const std::string path = Write(std::string(c.name) + ".fbx", AsciiFbx({Tetrahedron(0), broken}));
    EXPECT_EQ(AssimpTriangles(path), c.assimp_triangles) << c.name;
    EXPECT_EQ(ImportMeshError(path), path + ": " + c.error) << c.name;
    // The same in binary, named by the byte offset.
    const std::string binary = Write(std::string(c.name) + "_binary.fbx", BinaryFbx({Tetrahedron(0), broken}, 7400, true));
    EXPECT_THAT(ImportMeshError(binary), HasSubstr(binary + ": FBX byte ")) << c.name;
    EXPECT_THAT(ImportMeshError(binary), HasSubstr(c.error.substr(c.error.find(": ") + 2, 60))) << c.name;
  }
}

// Sound files whose first texture coordinates or normals are mapped by vertex through an index
// (ByVertice, IndexToDirect: one UVIndex per vertex, as the FBX specification has it): Assimp
// 5.2 takes them for one index per polygon corner and reads the mesh without them, with no
// error. The import reads on and warns, naming the line; without the index (Direct) Assimp
// reads them, and there is no warning. What the warning says Assimp lost, the mesh lacks.
TEST(CheckFbx, WhatAssimpDropsOfSoundFilesIsAWarningNamingTheLine) {
  FbxMesh by_vertex = Tetrahedron(0);
  by_vertex.uv_mapping = "ByVertice";  // one per vertex: 4 values, 4 indices
  by_vertex.uv_indices = {3, 2, 1, 0};
  const std::string uv_path = Write("uv_by_vertex_indexed.fbx", AsciiFbx({by_vertex}));
  MeshImportReport report;
  EXPECT_FALSE(ImportMesh(uv_path, {}, &report).has_uvs());
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_EQ(report.warnings[0],
            uv_path + ": FBX line 20: Geometry 100 ('g0')'s LayerElementUV 0 maps ByVertice, IndexToDirect, which "
            "Assimp 5.2 drops (it expects one UVIndex per polygon corner, 12, not per vertex, 4): the mesh is read "
            "without texture coordinates, and a texture on it is ignored; exported by polygon vertex "
            "(ByPolygonVertex), they are read");
  const std::string binary = Write("uv_by_vertex_indexed_binary.fbx", BinaryFbx({by_vertex}, 7400, true));
  EXPECT_FALSE(ImportMesh(binary, {}, &report).has_uvs());
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_THAT(report.warnings[0], HasSubstr(binary + ": FBX byte "));
  // By vertex directly (the UVIndex there is not read): read.
  FbxMesh direct = by_vertex;
  direct.uv_reference = "Direct";
  const std::string direct_path = Write("uv_by_vertex_direct.fbx", AsciiFbx({direct}));
  EXPECT_TRUE(ImportMesh(direct_path, {}, &report).has_uvs());
  EXPECT_TRUE(report.warnings.empty());
  // Normals the same way (a layer element of the first normals added to the sound mesh):
  // read without them, and the mesh's normals come from the repair.
  std::string normals_file = AsciiFbx({Tetrahedron(0)});
  normals_file.replace(normals_file.find("\t\tLayer: 0 {"), 0,
                       "\t\tLayerElementNormal: 0 {\n\t\t\tMappingInformationType: \"ByVertice\"\n"
                       "\t\t\tReferenceInformationType: \"IndexToDirect\"\n"
                       "\t\t\tNormals: *6 {\n\t\t\t\ta: 0,0,1,1,0,0\n\t\t\t}\n"
                       "\t\t\tNormalsIndex: *4 {\n\t\t\t\ta: 0,1,0,1\n\t\t\t}\n\t\t}\n");
  normals_file.replace(normals_file.find("\t\t}\n\t}\n\tModel:"), 0,
                       "\t\t\tLayerElement:  {\n\t\t\t\tType: \"LayerElementNormal\"\n\t\t\t\tTypedIndex: 0\n"
                       "\t\t\t}\n");
  const std::string normals_path = Write("normals_by_vertex_indexed.fbx", normals_file);
  EXPECT_FALSE(ImportMesh(normals_path, {}, &report).has_normals());
  ASSERT_EQ(report.warnings.size(), 1u) << normals_file;
  EXPECT_THAT(report.warnings[0], HasSubstr("'s LayerElementNormal 0 maps ByVertice, IndexToDirect, which Assimp 5.2 "
                                            "drops (it expects one NormalsIndex per polygon corner, 12, not per "
                                            "vertex, 4): the mesh is read without these normals, and gets computed "
                                            "ones"));
  // The same mesh with its normals by polygon corner: read, no warning.
  std::string by_corner = normals_file;
  by_corner.replace(by_corner.find("\"ByVertice\""), 11, "\"ByPolygonVertex\"");
  by_corner.replace(by_corner.find("NormalsIndex: *4 {\n\t\t\t\ta: 0,1,0,1"), 36,
                    "NormalsIndex: *12 {\n\t\t\t\ta: 0,1,0,1,0,1,0,1,0,1,0,1");
  const std::string by_corner_path = Write("normals_by_corner_indexed.fbx", by_corner);
  EXPECT_TRUE(ImportMesh(by_corner_path, {}, &report).has_normals()) << by_corner;
  EXPECT_TRUE(report.warnings.empty());
}

// ASCII numbers as Assimp misreads them, strings and braces as its tokenizer splits them.
TEST(CheckFbx, AsciiWordsAreCheckedAsAssimpReadsThem) {
  const std::string sound = AsciiFbx({Tetrahedron(0), Tetrahedron(2)});
  struct Case {
    const char* name;
    std::string from, to;
    int assimp_triangles;  // -1: Assimp refuses the file too, naming no line
    std::string error;
  };
  const std::vector<Case> cases = {
      {"glued_word", "a: 2,0,0,3,0,0", "a: 2,0,0,3.0x,0,0", 8, "FBX line 36: Geometry 101 ('g1')'s Vertices holds '3.0x', expected a number"},
      {"long_number", "a: 2,0,0,3,0,0", "a: 2,0,0,3.000000000000000000000000000000,0,0", 8,
       "FBX line 36: Geometry 101 ('g1')'s Vertices holds the number '3.0000000000000000000000...' of 32 characters; "
       "Assimp's reader reads one of more than 31 as 0"},
      {"fraction_index", "a: 0,2,-2,0,1,-4,0,3,-3,1,2,-4", "a: 0,2,-2,0,1,-4,0,3,-3,1.5,2,-4", 4,
       "FBX line 39: Geometry 101 ('g1')'s PolygonVertexIndex holds '1.5', expected a whole number within 32 bits"},
      {"count_differs", "Vertices: *12 {\n\t\t\ta: 2", "Vertices: *13 {\n\t\t\ta: 2", 8,
       "FBX line 35: Geometry 101 ('g1')'s Vertices declares 13 values (*13) and holds 12"},
      {"stray_close", "Connections:  {", "}\nConnections:  {", -1,
       "FBX line 62: a '}' that closes no '{' before more text (Assimp's reader stops there and drops the rest)"},
      {"nul_byte", "Connections:  {", std::string("Conn\0ections:  {", 16), -1,
       "FBX line 62: a NUL byte before more text (Assimp's reader stops at it and drops the rest)"},
      {"unclosed_string", "}\n", "}\nCreator: \"shaderlamps\n", -1, "FBX line 68: a string that is never closed (no second '\"')"},
  };
  for (const Case& c : cases) {
    std::string text = sound;
    const size_t at = text.rfind(c.from);  // the second mesh's, or the one place
    ASSERT_NE(at, std::string::npos) << c.name;
    text.replace(at, c.from.size(), c.to);
    const std::string path = Write(std::string(c.name) + ".fbx", text);
    EXPECT_EQ(AssimpTriangles(path), c.assimp_triangles) << c.name;
    EXPECT_EQ(ImportMeshError(path), path + ": " + c.error) << c.name;
  }
  // Scopes nested past any FBX file's depth (Assimp's parser recursed once per level).
  std::string deep = sound, nested;
  for (int i = 0; i < 70; ++i) nested = "Deep: {" + nested + "}";
  deep.insert(deep.find("Connections:"), nested + "\n");
  const std::string deep_path = Write("deep.fbx", deep);
  EXPECT_EQ(ImportMeshError(deep_path), deep_path + ": FBX line 62: scopes nested more than 64 deep");
}

// Binary records as Assimp's tokenizer reads them, and compressed arrays that do not inflate to
// what they declare (Assimp filled the rest with zeros).
TEST(CheckFbx, BinaryRecordsAndArraysAreChecked) {
  const std::vector<FbxMesh> meshes{Tetrahedron(0), Tetrahedron(2)};
  const std::string sound = BinaryFbx(meshes, 7400, true);
  // The second mesh's Vertices: its compressed array's element count (4 bytes after 'd').
  const std::string vertices_name = std::string("\x08Vertices", 9);
  const size_t second_vertices = sound.find(vertices_name, sound.find(vertices_name) + 1);
  ASSERT_NE(second_vertices, std::string::npos);
  const size_t count_at = second_vertices + vertices_name.size() + 1;
  {
    std::string bytes = sound;
    const uint32_t count = 13;  // the data inflates to 12 doubles
    std::memcpy(bytes.data() + count_at, &count, 4);
    const std::string path = Write("declares_more.fbx", bytes);
    EXPECT_EQ(ImportMeshError(path), fmt::format("{}: FBX byte {}: Geometry 101 ('g1')'s Vertices's compressed data "
                                                 "inflates to 96 bytes, not the 104 its elements take",
                                                 path, count_at - 1));
  }
  {
    std::string bytes = sound;
    const uint32_t count = 11;
    std::memcpy(bytes.data() + count_at, &count, 4);
    const std::string path = Write("declares_fewer.fbx", bytes);
    EXPECT_EQ(ImportMeshError(path), fmt::format("{}: FBX byte {}: Geometry 101 ('g1')'s Vertices's compressed data "
                                                 "inflates to more than the 88 bytes its elements take",
                                                 path, count_at - 1));
  }
  {
    std::string bytes = sound;
    bytes[count_at - 1] = 'q';
    const std::string path = Write("unknown_type.fbx", bytes);
    EXPECT_THAT(ImportMeshError(path), HasSubstr("Vertices's property has the unknown type code 0x71"));
  }
  {
    std::string bytes = sound.substr(0, sound.size() - 200);  // cut inside the Connections
    const std::string path = Write("cut.fbx", bytes);
    EXPECT_THAT(ImportMeshError(path), HasSubstr("lies past the end of the file"));
  }
  {
    using Node = BinaryFbxWriter::Node;
    Node deep{"Deep", {int32_t(1)}, {}};
    for (int i = 0; i < 70; ++i) deep = Node{"Deep", {int32_t(1)}, {deep}};
    const std::string path = Write("deep_binary.fbx", BinaryFbxWriter(7400, false).Write({deep}));
    EXPECT_EQ(ImportMeshError(path), path + ": FBX byte 1435: nodes nested more than 64 deep");
  }
}

// GlobalSettings' P: "name", "int", "Integer", "", value lines for `values`.
std::string Settings(const std::vector<std::pair<std::string, std::string>>& values) {
  std::string text = "GlobalSettings:  {\n\tVersion: 1000\n\tProperties70:  {\n";
  for (const auto& [name, value] : values) text += fmt::format("\t\tP: \"{}\", \"int\", \"Integer\", \"\",{}\n", name, value);
  return text + "\t}\n}\n";
}

// Assimp leaves an FBX file's declared frame unapplied; ImportMesh applies it: the axes
// (right, up, front) and the unit of GlobalSettings, FBX's default frame (y up, centimetres)
// where the file declares none. Two unit tetrahedra, the second 2 along the file's x.
TEST(CheckFbx, TheDeclaredFrameIsApplied) {
  const std::vector<FbxMesh> meshes{Tetrahedron(0), Tetrahedron(2)};
  MeshImportReport report;
  const auto import = [&](const std::string& name, const std::string& settings, UpAxis up_axis = UpAxis::kAuto) {
    return ImportMesh(Write(name, AsciiFbx(meshes, "", settings)), {.up_axis = up_axis}, &report);
  };
  const Vec3d extent(3, 1, 1);  // the file's
  // y up, +z to the front, centimetres: the file's (x, y, z) is the world's 0.01 (x, -z, y).
  const TriangleMesh y_up = import("frame_default.fbx", "");
  EXPECT_LT((y_up.Bounds().max() - Vec3d(0.03, 0, 0.01)).norm(), 1e-7);
  EXPECT_LT((y_up.Bounds().min() - Vec3d(0, -0.01, 0)).norm(), 1e-7);
  EXPECT_NEAR(SignedVolume(y_up), 2e-6 / 6, 1e-12);
  EXPECT_EQ(report.reader, "Autodesk FBX Importer");
  EXPECT_EQ(DescribeFrame(report), "+y up, +z to the front, centimetres (the file's GlobalSettings)");
  // 3ds Max's frame in metres: x right, z up, -y to the front; the world's.
  const std::vector<std::pair<std::string, std::string>> z_up_m = {
      {"UpAxis", "2"}, {"FrontAxis", "1"}, {"FrontAxisSign", "-1"}, {"CoordAxis", "0"}, {"UnitScaleFactor", "100"}};
  const TriangleMesh z_up = import("frame_z_up.fbx", Settings(z_up_m));
  EXPECT_LT((z_up.Bounds().max() - extent).norm(), 1e-6);
  EXPECT_LT(z_up.Bounds().min().norm(), 1e-6);
  EXPECT_NEAR(SignedVolume(z_up), 2.0 / 6, 1e-6);
  EXPECT_EQ(DescribeFrame(report), "+z up, -y to the front, metres (the file's GlobalSettings)");
  // Left-handed axes (+z to the back): a mirror, (x, z, y); the winding reversed with it, so
  // the solids keep their outside (a positive volume).
  const TriangleMesh left = import("frame_left_handed.fbx", Settings({{"FrontAxisSign", "-1"}, {"UnitScaleFactor", "100"}}));
  EXPECT_LT((left.Bounds().max() - extent).norm(), 1e-6);
  EXPECT_NEAR(SignedVolume(left), 2.0 / 6, 1e-6);
  EXPECT_EQ(DescribeFrame(report), "+y up, -z to the front, metres (the file's GlobalSettings), left-handed: mirrored");
  // The caller's up axis replaces the file's axes, not its unit.
  const TriangleMesh as_z = import("frame_default_as_z.fbx", "", UpAxis::kZ);
  EXPECT_LT((as_z.Bounds().max() - 0.01 * extent).norm(), 1e-8);
  EXPECT_EQ(DescribeFrame(report), "+z up, -y to the front, centimetres (the caller's up axis)");
  // Axes and units that are no frame.
  const auto error = [&](const std::string& name, const std::vector<std::pair<std::string, std::string>>& values) {
    const std::string path = Write(name, AsciiFbx(meshes, "", Settings(values)));
    return ImportMeshError(path).substr(path.size() + 2);
  };
  EXPECT_EQ(error("frame_axis_3.fbx", {{"UpAxis", "3"}}),
            "FBX line 9: GlobalSettings' UpAxis must be 0, 1 or 2 (the file's x, y or z axis)");
  EXPECT_EQ(error("frame_sign_0.fbx", {{"UpAxis", "1"}, {"UpAxisSign", "0"}}), "FBX line 10: GlobalSettings' UpAxisSign must be 1 or -1");
  EXPECT_EQ(error("frame_same_axes.fbx", {{"UpAxis", "2"}}),
            "FBX line 9: GlobalSettings' CoordAxis, UpAxis and FrontAxis (0, 2, 2) must be three different axes");
  EXPECT_EQ(error("frame_unit_0.fbx", {{"UnitScaleFactor", "0"}}),
            "FBX line 9: GlobalSettings' UnitScaleFactor must be a number > 0 (centimetres per unit)");
}

// A Model connected to itself as its parent sent Assimp's reader into endless recursion (a
// fuzzer's file, which crashed it); so does a cycle through two Models.
TEST(CheckFbx, ModelConnectionsMustNotFormACycle) {
  const std::string found = std::string(SL_SOURCE_DIR) + "/tests/data/broken/fbx_endless_recursion.fbx";
  EXPECT_EQ(ImportMeshError(found), found + ": FBX line 213: Model 1000003 is connected to itself as its parent "
                                            "(Assimp's reader would recurse without end)");
  const std::string path =
      Write("model_cycle.fbx", AsciiFbx({Tetrahedron(0), Tetrahedron(2)}, "\tC: \"OO\", 200, 201\n\tC: \"OO\", 201, 200\n"));
  EXPECT_THAT(ImportMeshError(path), HasSubstr("the Models' connections form a cycle"));
  // A Model with two parents is no cycle.
  const std::string two_parents =
      Write("model_two_parents.fbx", AsciiFbx({Tetrahedron(0), Tetrahedron(2)}, "\tC: \"OO\", 201, 200\n"));
  EXPECT_NO_THROW(CheckFbx(two_parents, ReadFileToString(two_parents)));
}

}  // namespace
}  // namespace shaderlamps
