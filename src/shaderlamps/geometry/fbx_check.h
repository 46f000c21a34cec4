// The check ImportMesh runs on an FBX file (binary or ASCII) before Assimp 5.2 reads it.
//
// Assimp's FBX reader drops an object it cannot read and reads on, so a broken mesh among a
// file's several was lost without an error, and tried on a file of two meshes it also lost,
// silently: a mesh's last polygon when its last index was not negative (the end of a polygon
// is written as -(i + 1)); the whole mesh when one index was past its vertices, when its
// vertex array did not hold a whole number of xyz triples, or when an index was "1.5"; any
// number of more than 31 characters (read as 0); a coordinate such as "1.0x" (read as 1.0).
// Texture coordinates or normals whose count does not match their mapping were dropped, or
// read past their array. A Model connected to itself sent the reader into endless recursion.
//
// So the file's node tree is read as Assimp's tokenizers split it (binary FBX: the node
// records, their property records and zlib-compressed arrays; ASCII FBX: keys, values,
// strings, comments and braces), and every Geometry of class Mesh is checked as Assimp's
// MeshGeometry reads it: its Vertices and PolygonVertexIndex, and each layer element its Layer
// refers to (texture coordinates, normals, colours, tangents, binormals and materials) against
// the vertices or polygon corners its mapping says it has; then Model connections must not
// form a cycle. Files older than FBX 7.1, which Assimp refuses by name, are left to it.
#pragma once

#include <string>
#include <string_view>

namespace shaderlamps {

// Throws FileError naming `path` and the line (ASCII) or byte offset (binary) of the first
// problem in `file`, the FBX file's bytes.
void CheckFbx(const std::string& path, std::string_view file);

}  // namespace shaderlamps
