// Normalised Direct Linear Transform for a 3x4 projection matrix (Hartley & Zisserman,
// "Multiple View Geometry", 2nd ed., Algorithm 4.2 with §7.1): points and pixels are
// translated to their centroids and scaled (mean distance sqrt(3) and sqrt(2)), the 2n x 12
// system A p = 0 is solved by SVD, and the normalisation undone.
//
// Degenerate input is detected and reported instead of returning a meaningless matrix:
//   - fewer than 6 correspondences;
//   - 3D points (nearly) on a plane or a line: the spread ratio sigma_3 / sigma_1 of the
//     normalised point cloud (singular values of its centred coordinates) is below
//     `min_spread_ratio` (plane), or sigma_2 / sigma_1 is (line);
//   - pixels (nearly) on a line: sigma_2 / sigma_1 of the pixels below the same bound;
//   - an ill-determined solution: the smallest two singular values of A within 1e-9 of each
//     other (relative), or a P whose left 3x3 block is singular.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "shaderlamps/calibration/correspondence.h"
#include "shaderlamps/geometry/types.h"

namespace shaderlamps {

struct DltOptions {
  double min_spread_ratio = 1e-3;
};

struct DltResult {
  std::optional<Mat34d> P;  // scaled so that ||P|| = 1 and det(P[:, :3]) > 0
  std::string failure;      // why there is no P: "no solution, because ..."
  double point_spread_ratio = 0;  // sigma_3 / sigma_1 of the 3D points
  double pixel_spread_ratio = 0;  // sigma_2 / sigma_1 of the pixels
};

// Uses the correspondences with weight > 0 (weights scale their rows).
DltResult EstimateProjectionMatrixDlt(const std::vector<Correspondence>& correspondences,
                                      const DltOptions& options = {});

// Spread ratios of a point set: singular values of the centred coordinates, sorted, divided
// by the largest. Used by DLT, PnP and the calibration report.
Vec3d PointSpread(const std::vector<Vec3d>& points);
Vec2d PixelSpread(const std::vector<Vec2d>& pixels);

}  // namespace shaderlamps
