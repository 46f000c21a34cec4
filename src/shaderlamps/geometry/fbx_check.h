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
//
// The same read gives the frame the file declares, which Assimp 5.2 leaves unapplied: the
// axes and the unit of its GlobalSettings; and what Assimp drops of sound files, as warnings.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "shaderlamps/geometry/types.h"

namespace shaderlamps {

// The frame of an FBX file's coordinates, from its GlobalSettings: which file axis points
// right (CoordAxis), up (UpAxis) and to the front, toward a viewer facing the model
// (FrontAxis), each with its sign (the *AxisSign properties), and the unit (UnitScaleFactor
// centimetres). What a file leaves out takes the FBX SDK's defaults, as Assimp's reader does:
// x right, y up, +z to the front, centimetres (Maya's and Blender's frame).
struct FbxFrame {
  // The world's axes (x right, z up, -y to the front; right-handed) from the file's: a
  // rotation, or a rotation and a mirror where the file's axes are left-handed (determinant -1).
  Mat3d world_from_file = Mat3d::Identity();
  double metres_per_unit = 0.01;
};

// What CheckFbx finds in a file it lets Assimp read.
struct FbxCheck {
  FbxFrame frame;  // the frame the file declares
  // What Assimp 5.2 reads without, with no error, in sound files: a mesh's first texture
  // coordinates or normals mapped by vertex through an index (ByVertice, IndexToDirect, as the
  // FBX SDK may write them), which its reader takes for one index per polygon corner and drops
  // unless the mesh has as many corners as vertices. One line each, "path: FBX line N: ..."
  // (or "byte N"), saying what the mesh is read without.
  std::vector<std::string> warnings;
};

// Throws FileError naming `path` and the line (ASCII) or byte offset (binary) of the first
// problem in `file`, the FBX file's bytes, among them GlobalSettings' axes that are not three
// different ones of 0, 1, 2 with signs of 1 or -1, or a unit that is not a number > 0.
FbxCheck CheckFbx(const std::string& path, std::string_view file);

}  // namespace shaderlamps
