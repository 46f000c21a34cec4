// Topology analysis and repair for real-world meshes (scans, STL exports, repair-practice
// files): vertices are welded by exact position, so UV seams and STL's unshared corners do
// not count as boundaries. Repair removes degenerate triangles, makes face orientation
// consistent within each edge-connected piece (BFS over manifold edges), turns closed pieces
// outward (positive signed volume; or inward, as asked), and computes vertex normals with a
// crease angle.
#pragma once

#include <cstddef>

#include "shaderlamps/geometry/triangle_mesh.h"

namespace shaderlamps {

struct MeshTopology {
  size_t num_triangles = 0;
  size_t num_vertices = 0;            // as stored
  size_t num_welded_vertices = 0;     // distinct positions
  size_t num_edges = 0;
  size_t num_boundary_edges = 0;      // one face
  size_t num_nonmanifold_edges = 0;   // three or more faces
  size_t num_inconsistent_edges = 0;  // oriented edges (u -> v) used by 2+ faces
  // Manifold edges whose two faces traverse it in the same direction. Unlike the count above
  // (which a non-manifold edge with 3 faces always adds to), 0 means consistently oriented.
  size_t num_inconsistent_manifold_edges = 0;
  size_t num_degenerate_triangles = 0;
  size_t num_components = 0;          // pieces connected through manifold edges
  size_t num_closed_components = 0;   // pieces with no boundary or non-manifold edge
};

MeshTopology AnalyzeTopology(const TriangleMesh& mesh);

// Whether every piece of the mesh is closed (no boundary or non-manifold edge), consistently
// oriented and turned outward (positive signed volume), as RepairMesh leaves closed pieces:
// then, from any point outside the solid, the first surface a ray meets faces the point
// (counter-clockwise seen from it), so a depth-tested pass may cull back faces. False for an
// empty mesh.
bool IsClosedAndOutward(const TriangleMesh& mesh);

struct MeshRepairOptions {
  bool remove_degenerate = true;
  bool orient = true;
  // Closed pieces are turned inward (negative signed volume) instead of outward: the surface
  // of a cavity seen from inside, such as a room modelled as one closed box.
  bool closed_pieces_inward = false;
  bool compute_normals = true;  // replaces existing normals
  double crease_angle_deg = 40.0;  // faces meeting at a sharper angle keep separate normals
};

struct MeshRepairReport {
  MeshTopology before;
  MeshTopology after;
  size_t removed_degenerate_triangles = 0;
  size_t flipped_triangles = 0;
  size_t reoriented_edges = 0;  // inconsistent before, consistent after
  size_t closed_components_turned_outward = 0;
  size_t closed_components_turned_inward = 0;  // with closed_pieces_inward
};

MeshRepairReport RepairMesh(TriangleMesh* mesh, const MeshRepairOptions& options = {});

// Per-vertex unit normals, area weighted over faces within `crease_angle_deg` of each other
// around a position; vertices are split where faces meet at a sharper crease. Degenerate
// faces take the normal of their neighbours; never produces NaN.
void ComputeVertexNormals(TriangleMesh* mesh, double crease_angle_deg);

}  // namespace shaderlamps
