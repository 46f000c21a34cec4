// Mesh files through Assimp: OBJ, PLY, STL, glTF/GLB, OFF, 3DS, Collada and the other formats
// it reads. Node transforms are baked in, polygons triangulated, points and lines dropped.
// The importer converts to the project's world convention (metres, z up) with the options
// below; it never returns NaN positions. Export writes PLY, OBJ (+ .mtl), STL or GLB.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "shaderlamps/geometry/triangle_mesh.h"

namespace shaderlamps {

// The axis that is up in a mesh file. kAuto is the format's own convention: +y for glTF and
// GLB (the glTF 2.0 specification), and for Collada and 3DS as Assimp returns them (it applies
// a Collada file's <up_axis> and unit and turns 3DS's z up, each to y up); for FBX the axes
// and unit the file declares (its GlobalSettings, which Assimp leaves unapplied: fbx_check.h's
// FbxFrame); +z for the rest (STL, PLY, OBJ and OFF define none; CAD and 3D-printing tools
// write z up). kZ or kY for an FBX file replace its declared axes, not its unit; for Collada
// and 3DS they describe Assimp's y-up result, not the file.
enum class UpAxis { kAuto, kZ, kY };

// The names project files and the command line use: "auto", "z", "y" (nullopt for others).
const char* UpAxisName(UpAxis up_axis);
std::optional<UpAxis> UpAxisFromName(const std::string& name);

struct MeshImportOptions {
  // Multiplies positions (0.001 for files in millimetres), after an FBX file's own unit has
  // made them metres. Must be finite and > 0.
  double unit_scale = 1.0;
  // A y-up file is rotated to z up: its (x, y, z) becomes (x, -z, y).
  UpAxis up_axis = UpAxis::kAuto;
  // Runs Assimp's reader in a child process (fork), which sends the mesh back through a pipe:
  // a crash inside Assimp on a broken file ends the child, and ImportMesh throws an InputError
  // naming the file, the reader and the signal instead of the caller ending. Nothing the
  // reader writes in memory reaches the caller. The fuzz targets turn it off, to see those
  // crashes themselves.
  bool isolate_reader = true;
  // With isolate_reader, the child is stopped once it has run this many seconds, and
  // ImportMesh throws an InputError saying so: a reader caught in a loop on a broken file ends
  // instead of hanging the caller. 0: ReaderTimeLimit(the file's size); infinity: no limit.
  double reader_time_limit_s = 0;
};

// The automatic time limit for reading a file of `file_bytes`: 60 s plus 2 s per MB (1e6
// bytes). Assimp's OBJ reader takes about 0.07 s per MB in a child process here
// (docs/performance.md): a sound file meets the limit only on a machine some 30 times slower.
double ReaderTimeLimit(uintmax_t file_bytes);

// The name of the Assimp importer ImportMesh hands the file at `path` to ("Stanford Polygon
// Library (PLY) Importer"), predicted before reading as Assimp chooses it: by the name's
// extension, then by the content when the importers of the extension refuse the file or there
// are none; by content only among the extension's importers and those of PLY, OFF, OBJ,
// Collada, STL, glTF/GLB and FBX, whose files ImportMesh checks. Empty if no importer would
// take it. ImportMesh runs its PLY, OFF, OBJ, Collada, STL, glTF and FBX checks on what this
// predicts, whatever the file's name.
std::string MeshImporterFor(const std::string& path);

// The up axis `up_axis` means for the file at `path`: kAuto resolved by its extension (y for
// .fbx, FBX's default frame; ImportMesh reads the frame an FBX file declares).
UpAxis ResolvedUpAxis(const std::string& path, UpAxis up_axis);

// How ImportMesh read a file: which of Assimp's readers, and the frame it took the file's
// coordinates in (world = world_from_file * (metres_per_unit * unit_scale * file)).
struct MeshImportReport {
  std::string reader;  // Assimp's importer ("Autodesk FBX Importer")
  Mat3d world_from_file = Mat3d::Identity();
  double metres_per_unit = 1.0;  // the file's unit: an FBX file's declared one, else 1 (Assimp
                                 // has already made a Collada file's metres)
  double unit_scale = 1.0;       // MeshImportOptions::unit_scale
  // Where the axes came from: the caller's up axis, the format's convention, Assimp's reader
  // (it turns every Collada and 3DS file y up, a Collada file's <up_axis> and <unit>
  // applied), or the file (FBX's GlobalSettings).
  enum class FrameFrom { kCaller, kFormat, kReader, kFile } frame_from = FrameFrom::kFormat;
  // What the reader read without, of a sound file, one line each naming the file and where in
  // it (FbxCheck::warnings); ImportMesh also logs them as warnings.
  std::vector<std::string> warnings;
};

// The frame of `report` in words: "+y up, +z to the front, centimetres (the file's
// GlobalSettings)", with the mirror of left-handed axes and a unit scale other than 1.
std::string DescribeFrame(const MeshImportReport& report);

// Throws InputError naming `path` if the file cannot be read, is not a mesh, contains no
// triangles or contains non-finite coordinates, if Assimp's reader crashes on it (with
// `isolate_reader`) or runs past its time limit, and, before Assimp reads it, where a PLY,
// OFF, OBJ, Collada, ASCII STL, glTF 2 or FBX file holds what Assimp would misread, crash on
// or refuse without naming the line (docs/file_formats.md, "Meshes"); such errors name the
// line (the JSON path in a glTF file, the byte offset in a binary FBX file).
// Fills `report` where given.
TriangleMesh ImportMesh(const std::string& path, const MeshImportOptions& options = {},
                        MeshImportReport* report = nullptr);

// Writes atomically; the format follows the extension (.ply, .obj, .stl, .glb). A GLB file is
// written y up, as glTF has it (ImportMesh with kAuto reads it back unchanged); the others z up.
void ExportMesh(const std::string& path, const TriangleMesh& mesh);

}  // namespace shaderlamps
