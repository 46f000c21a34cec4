#include "shaderlamps/geometry/triangle_mesh.h"

#include <unordered_map>

#include "shaderlamps/core/check.h"

namespace shaderlamps {

Box3d TriangleMesh::Bounds() const {
  Box3d box;
  for (const Vec3f& p : positions) box.extend(p.cast<double>());
  return box;
}

Vec3f TriangleMesh::FaceNormal(size_t i) const {
  const Vec3i& t = triangles[i];
  const Vec3f n = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
  const float length = n.norm();
  return length > 0 ? Vec3f(n / length) : Vec3f::Zero();
}

double TriangleMesh::TriangleArea(size_t i) const {
  const Vec3i& t = triangles[i];
  const Vec3d a = positions[t[0]].cast<double>();
  return 0.5 * (positions[t[1]].cast<double>() - a).cross(positions[t[2]].cast<double>() - a).norm();
}

double TriangleMesh::SurfaceArea() const {
  double area = 0;
  for (size_t i = 0; i < triangles.size(); ++i) area += TriangleArea(i);
  return area;
}

void TriangleMesh::Transform(const Rigid3d& b_from_a, double scale) {
  const Eigen::Matrix3f r = b_from_a.RotationMatrix().cast<float>();
  const Vec3f t = b_from_a.translation.cast<float>();
  for (Vec3f& p : positions) p = r * (static_cast<float>(scale) * p) + t;
  const float normal_sign = scale < 0 ? -1.0f : 1.0f;  // a mirror turns the normals with the surface
  for (Vec3f& n : normals) n = (normal_sign * (r * n)).normalized();
  if (scale < 0) {
    // A mirror flips the winding; keep triangles counter-clockwise from outside.
    for (Vec3i& tri : triangles) std::swap(tri[1], tri[2]);
  }
}

int TriangleMesh::MaterialIndex(const std::string& name) {
  for (size_t i = 0; i < material_names.size(); ++i) {
    if (material_names[i] == name) return static_cast<int>(i);
  }
  material_names.push_back(name);
  return static_cast<int>(material_names.size() - 1);
}

void TriangleMesh::Append(const TriangleMesh& other) {
  const bool normals_ok = (positions.empty() || has_normals()) && other.has_normals();
  const bool uvs_ok = (positions.empty() || has_uvs()) && other.has_uvs();
  if (!normals_ok) normals.clear();
  if (!uvs_ok) uvs.clear();
  const int offset = static_cast<int>(positions.size());
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  if (normals_ok) normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  if (uvs_ok) uvs.insert(uvs.end(), other.uvs.begin(), other.uvs.end());
  std::vector<int> remap(other.material_names.size());
  for (size_t i = 0; i < other.material_names.size(); ++i) remap[i] = MaterialIndex(other.material_names[i]);
  for (size_t i = 0; i < other.triangles.size(); ++i) {
    triangles.push_back(other.triangles[i] + Vec3i::Constant(offset));
    material_ids.push_back(remap[other.material_ids[i]]);
  }
}

void TriangleMesh::Validate() const {
  SL_CHECK(normals.empty() || normals.size() == positions.size());
  SL_CHECK(uvs.empty() || uvs.size() == positions.size());
  SL_CHECK_EQ(material_ids.size(), triangles.size());
  SL_CHECK(triangles.empty() || !material_names.empty());
  const int n = static_cast<int>(positions.size());
  for (const Vec3i& t : triangles) {
    SL_CHECK_MSG(t.minCoeff() >= 0 && t.maxCoeff() < n, "triangle index out of range");
  }
  for (int id : material_ids) SL_CHECK(id >= 0 && id < static_cast<int>(material_names.size()));
  for (const Vec3f& p : positions) SL_CHECK_MSG(p.allFinite(), "non-finite vertex position");
  for (const Vec3f& v : normals) SL_CHECK_MSG(v.allFinite(), "non-finite vertex normal");
}

}  // namespace shaderlamps
