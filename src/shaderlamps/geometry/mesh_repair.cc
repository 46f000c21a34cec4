#include "shaderlamps/geometry/mesh_repair.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <unordered_map>

namespace shaderlamps {
namespace {

struct PositionHash {
  size_t operator()(const Vec3f& p) const {
    uint32_t bits[3];
    for (int i = 0; i < 3; ++i) {
      const float v = p[i] + 0.0f;  // -0 and +0 weld together
      std::memcpy(&bits[i], &v, sizeof(float));
    }
    return (size_t(bits[0]) * 73856093u) ^ (size_t(bits[1]) * 19349663u) ^ (size_t(bits[2]) * 83492791u);
  }
};

// Vertex index -> welded index (distinct position).
std::vector<int> WeldByPosition(const TriangleMesh& mesh, size_t* num_welded) {
  std::unordered_map<Vec3f, int, PositionHash> index_of;
  index_of.reserve(mesh.positions.size());
  std::vector<int> welded(mesh.positions.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    Vec3f key = mesh.positions[i] + Vec3f::Zero();
    auto [it, inserted] = index_of.emplace(key, static_cast<int>(index_of.size()));
    welded[i] = it->second;
  }
  *num_welded = index_of.size();
  return welded;
}

// Two corners at one position: the triangle has no edges of its own.
bool RepeatsPosition(const TriangleMesh& mesh, const std::vector<int>& welded, size_t t) {
  const Vec3i& tri = mesh.triangles[t];
  const int a = welded[tri[0]], b = welded[tri[1]], c = welded[tri[2]];
  return a == b || b == c || a == c;
}

// Zero area: repeated positions or collinear corners.
bool IsDegenerate(const TriangleMesh& mesh, const std::vector<int>& welded, size_t t) {
  if (RepeatsPosition(mesh, welded, t)) return true;
  const Vec3i& tri = mesh.triangles[t];
  const Vec3d p0 = mesh.positions[tri[0]].cast<double>();
  return (mesh.positions[tri[1]].cast<double>() - p0)
             .cross(mesh.positions[tri[2]].cast<double>() - p0)
             .squaredNorm() == 0.0;
}

struct EdgeUse {
  uint64_t key;  // (min welded << 32) | max welded
  int triangle;
  bool forward;  // traversed from min to max
};

// Edge uses of the non-degenerate triangles, sorted by key.
std::vector<EdgeUse> CollectEdges(const TriangleMesh& mesh, const std::vector<int>& welded,
                                  const std::vector<char>& degenerate) {
  std::vector<EdgeUse> uses;
  uses.reserve(mesh.triangles.size() * 3);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (degenerate[t]) continue;
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = welded[mesh.triangles[t][k]];
      const uint32_t b = welded[mesh.triangles[t][(k + 1) % 3]];
      const uint32_t lo = std::min(a, b), hi = std::max(a, b);
      uses.push_back({(uint64_t(lo) << 32) | hi, static_cast<int>(t), a == lo});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.key != y.key ? x.key < y.key : x.triangle < y.triangle;
  });
  return uses;
}

// Calls f(begin, end) for each group of uses sharing an edge.
template <typename F>
void ForEachEdge(const std::vector<EdgeUse>& uses, F&& f) {
  for (size_t begin = 0; begin < uses.size();) {
    size_t end = begin + 1;
    while (end < uses.size() && uses[end].key == uses[begin].key) ++end;
    f(begin, end);
    begin = end;
  }
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void Union(int a, int b) { parent[Find(a)] = Find(b); }
};

struct Analysis {
  MeshTopology topology;
  std::vector<int> welded;
  std::vector<EdgeUse> uses;
  std::vector<char> degenerate;     // repeats a position: not part of any edge
  std::vector<int> component;       // per triangle, -1 for degenerate
  std::vector<char> component_closed;
};

Analysis Analyze(const TriangleMesh& mesh) {
  Analysis a;
  MeshTopology& topo = a.topology;
  topo.num_triangles = mesh.triangles.size();
  topo.num_vertices = mesh.positions.size();
  a.welded = WeldByPosition(mesh, &topo.num_welded_vertices);
  a.degenerate.resize(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    // Collinear (sliver) triangles still connect their edges; only repeated positions are
    // left out of the edge analysis.
    a.degenerate[t] = RepeatsPosition(mesh, a.welded, t);
    topo.num_degenerate_triangles += IsDegenerate(mesh, a.welded, t);
  }
  a.uses = CollectEdges(mesh, a.welded, a.degenerate);
  UnionFind pieces(mesh.triangles.size());
  std::vector<char> open_triangle(mesh.triangles.size(), 0);
  ForEachEdge(a.uses, [&](size_t begin, size_t end) {
    ++topo.num_edges;
    const size_t faces = end - begin;
    // An oriented edge used by more than one face: 0 on a consistently oriented manifold.
    size_t forward = 0;
    for (size_t i = begin; i < end; ++i) forward += a.uses[i].forward;
    topo.num_inconsistent_edges += (forward > 1) + (faces - forward > 1);
    if (faces == 1) {
      ++topo.num_boundary_edges;
      open_triangle[a.uses[begin].triangle] = 1;
    } else if (faces == 2) {
      if (a.uses[begin].forward == a.uses[begin + 1].forward) ++topo.num_inconsistent_manifold_edges;
      pieces.Union(a.uses[begin].triangle, a.uses[begin + 1].triangle);
    } else {
      ++topo.num_nonmanifold_edges;
      for (size_t i = begin; i < end; ++i) open_triangle[a.uses[i].triangle] = 1;
    }
  });
  a.component.assign(mesh.triangles.size(), -1);
  std::unordered_map<int, int> id_of_root;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (a.degenerate[t]) continue;
    auto [it, inserted] = id_of_root.emplace(pieces.Find(static_cast<int>(t)),
                                             static_cast<int>(id_of_root.size()));
    a.component[t] = it->second;
    if (inserted) a.component_closed.push_back(1);
    if (open_triangle[t]) a.component_closed[it->second] = 0;
  }
  topo.num_components = id_of_root.size();
  topo.num_closed_components =
      std::count(a.component_closed.begin(), a.component_closed.end(), char(1));
  return a;
}

// Six times the signed volume of the tetrahedron of triangle `t` and `origin`: summed over a
// closed piece, six times its volume (positive for an outward piece), whatever the origin.
double SignedVolume6(const TriangleMesh& mesh, size_t t, const Vec3d& origin) {
  const Vec3i& tri = mesh.triangles[t];
  const Vec3d p0 = mesh.positions[tri[0]].cast<double>() - origin;
  const Vec3d p1 = mesh.positions[tri[1]].cast<double>() - origin;
  const Vec3d p2 = mesh.positions[tri[2]].cast<double>() - origin;
  return p0.dot(p1.cross(p2));
}

}  // namespace

MeshTopology AnalyzeTopology(const TriangleMesh& mesh) { return Analyze(mesh).topology; }

bool IsClosedAndOutward(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return false;
  const Analysis a = Analyze(mesh);
  const MeshTopology& t = a.topology;
  if (t.num_boundary_edges > 0 || t.num_nonmanifold_edges > 0 || t.num_inconsistent_manifold_edges > 0) return false;
  // Each piece's signed volume, about the bounds' centre for precision.
  const Vec3d centre = mesh.Bounds().center();
  std::vector<double> volume(t.num_components, 0.0);
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (a.component[i] < 0) continue;  // degenerate: no area, no edges
    volume[a.component[i]] += SignedVolume6(mesh, i, centre);
  }
  return std::all_of(volume.begin(), volume.end(), [](double v) { return v > 0; });
}

MeshRepairReport RepairMesh(TriangleMesh* mesh, const MeshRepairOptions& options) {
  MeshRepairReport report;
  {
    const Analysis before = Analyze(*mesh);
    report.before = before.topology;
  }

  // Step 1: remove degenerate triangles.
  if (options.remove_degenerate) {
    size_t welded_count = 0;
    const std::vector<int> welded = WeldByPosition(*mesh, &welded_count);
    size_t kept = 0;
    for (size_t t = 0; t < mesh->triangles.size(); ++t) {
      if (IsDegenerate(*mesh, welded, t)) continue;
      mesh->triangles[kept] = mesh->triangles[t];
      mesh->material_ids[kept] = mesh->material_ids[t];
      ++kept;
    }
    report.removed_degenerate_triangles = mesh->triangles.size() - kept;
    mesh->triangles.resize(kept);
    mesh->material_ids.resize(kept);
  }

  // Step 2: consistent orientation per piece, outward for closed pieces.
  if (options.orient && !mesh->triangles.empty()) {
    const Analysis a = Analyze(*mesh);
    const size_t n = mesh->triangles.size();
    // Manifold neighbours: for each triangle, (neighbour, this triangle's direction on the
    // shared edge, the neighbour's direction).
    struct Link { int other; bool self_forward, other_forward; };
    std::vector<std::vector<Link>> links(n);
    ForEachEdge(a.uses, [&](size_t begin, size_t end) {
      if (end - begin != 2) return;
      const EdgeUse& u = a.uses[begin];
      const EdgeUse& v = a.uses[begin + 1];
      if (u.triangle == v.triangle) return;
      links[u.triangle].push_back({v.triangle, u.forward, v.forward});
      links[v.triangle].push_back({u.triangle, v.forward, u.forward});
    });
    std::vector<char> flip(n, 0), visited(n, 0);
    std::vector<std::vector<int>> members(a.topology.num_components);
    std::vector<int> queue;
    for (size_t seed = 0; seed < n; ++seed) {
      if (visited[seed] || a.component[seed] < 0) continue;
      std::vector<int>& piece = members[a.component[seed]];
      visited[seed] = 1;
      queue.assign(1, static_cast<int>(seed));
      while (!queue.empty()) {
        const int t = queue.back();
        queue.pop_back();
        piece.push_back(t);
        for (const Link& link : links[t]) {
          if (visited[link.other]) continue;
          visited[link.other] = 1;
          const bool self_effective = link.self_forward != bool(flip[t]);
          // Consistent neighbours traverse the shared edge in opposite directions.
          flip[link.other] = link.other_forward == self_effective;
          queue.push_back(link.other);
        }
      }
    }
    for (size_t c = 0; c < members.size(); ++c) {
      std::vector<int>& piece = members[c];
      // Keep the majority orientation of an open piece (fewest changes to the author's mesh);
      // a closed piece points outward (or inward, as asked).
      size_t flipped = 0;
      for (int t : piece) flipped += flip[t];
      bool invert = 2 * flipped > piece.size();
      if (a.component_closed[c]) {
        Vec3d centroid = Vec3d::Zero();
        for (int t : piece) centroid += mesh->positions[mesh->triangles[t][0]].cast<double>();
        centroid /= double(piece.size());
        double volume = 0;
        for (int t : piece) {
          const double v = SignedVolume6(*mesh, t, centroid);
          volume += flip[t] ? -v : v;
        }
        invert = options.closed_pieces_inward ? volume > 0 : volume < 0;
        if (invert) ++(options.closed_pieces_inward ? report.closed_components_turned_inward
                                                    : report.closed_components_turned_outward);
      }
      if (invert) {
        for (int t : piece) flip[t] = !flip[t];
      }
    }
    for (size_t t = 0; t < n; ++t) {
      if (flip[t]) {
        std::swap(mesh->triangles[t][1], mesh->triangles[t][2]);
        ++report.flipped_triangles;
      }
    }
  }

  // Step 3: normals.
  if (options.compute_normals) ComputeVertexNormals(mesh, options.crease_angle_deg);

  report.after = AnalyzeTopology(*mesh);
  report.reoriented_edges = report.before.num_inconsistent_edges > report.after.num_inconsistent_edges
                                ? report.before.num_inconsistent_edges - report.after.num_inconsistent_edges
                                : 0;
  return report;
}

void ComputeVertexNormals(TriangleMesh* mesh, double crease_angle_deg) {
  const size_t num_triangles = mesh->triangles.size();
  size_t num_welded = 0;
  const std::vector<int> welded = WeldByPosition(*mesh, &num_welded);
  // Area-weighted face normals (unnormalised cross products) and unit directions.
  std::vector<Vec3d> area_normal(num_triangles);
  std::vector<Vec3d> unit_normal(num_triangles);
  std::vector<std::vector<int>> around(num_welded);
  for (size_t t = 0; t < num_triangles; ++t) {
    const Vec3i& tri = mesh->triangles[t];
    const Vec3d p0 = mesh->positions[tri[0]].cast<double>();
    area_normal[t] = (mesh->positions[tri[1]].cast<double>() - p0)
                         .cross(mesh->positions[tri[2]].cast<double>() - p0);
    const double length = area_normal[t].norm();
    unit_normal[t] = length > 0 ? Vec3d(area_normal[t] / length) : Vec3d::Zero();
    for (int k = 0; k < 3; ++k) around[welded[tri[k]]].push_back(static_cast<int>(t));
  }
  const double cos_crease = std::cos(crease_angle_deg * M_PI / 180.0);

  // Normal of each corner, then split vertices whose corners disagree.
  std::vector<Vec3f> new_positions, new_normals;
  std::vector<Vec2f> new_uvs;
  std::vector<std::vector<std::pair<Vec3f, int>>> variants(mesh->positions.size());
  for (size_t t = 0; t < num_triangles; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int vertex = mesh->triangles[t][k];
      Vec3d sum = Vec3d::Zero();
      if (unit_normal[t].squaredNorm() > 0) {
        for (int other : around[welded[vertex]]) {
          if (unit_normal[other].dot(unit_normal[t]) >= cos_crease) sum += area_normal[other];
        }
      } else {
        // A degenerate face borrows the normals of everything around the position.
        for (int other : around[welded[vertex]]) sum += area_normal[other];
      }
      Vec3f normal = sum.squaredNorm() > 0 ? Vec3f(sum.normalized().cast<float>()) : Vec3f(0, 0, 1);
      int index = -1;
      for (const auto& [existing, existing_index] : variants[vertex]) {
        if (existing.dot(normal) > 0.9999f) {
          index = existing_index;
          break;
        }
      }
      if (index < 0) {
        index = static_cast<int>(new_positions.size());
        new_positions.push_back(mesh->positions[vertex]);
        new_normals.push_back(normal);
        if (mesh->has_uvs()) new_uvs.push_back(mesh->uvs[vertex]);
        variants[vertex].emplace_back(normal, index);
      }
      mesh->triangles[t][k] = index;
    }
  }
  mesh->positions = std::move(new_positions);
  mesh->normals = std::move(new_normals);
  mesh->uvs = std::move(new_uvs);
}

}  // namespace shaderlamps
