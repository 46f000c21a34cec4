// Fiducial correspondences: a known 3D point on the object (world frame, the project's units)
// and the projector pixel that lights it (pixel convention of docs/conventions.md: origin at
// the top-left corner of the top-left pixel). The CSV file has the header id,x,y,z,u,v and
// an optional weight column (default 1; 0 excludes a row).
#pragma once

#include <string>
#include <vector>

#include "shaderlamps/geometry/types.h"

namespace shaderlamps {

struct Correspondence {
  std::string id;
  Vec3d point_in_world = Vec3d::Zero();
  Vec2d pixel = Vec2d::Zero();
  double weight = 1.0;
  int line = 0;  // line in the file it came from, 0 if none
};

// Reads a fiducial CSV. Errors (InputError, naming file and line): a missing column,
// a non-finite number, a duplicate id, a negative weight, fewer than 6 rows.
std::vector<Correspondence> ReadFiducialsCsv(const std::string& path);
// Writes atomically with full double precision.
void WriteFiducialsCsv(const std::string& path, const std::vector<Correspondence>& fiducials);

}  // namespace shaderlamps
