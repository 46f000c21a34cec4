// Test data: Oxford VGG "Merton College I" (../shared/data/merton). Two 1024x768 views with
// ground-truth P; their pixel origin is the centre of the top-left pixel, so +0.5 converts
// to ours (and the given P is shifted the same way). Shared by the calibration tests.
#pragma once

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "shaderlamps/calibration/correspondence.h"

namespace shaderlamps::merton_data {

inline const std::string kMerton = std::string(SL_SHARED_DATA_DIR) + "/merton/";

inline std::vector<std::vector<double>> ReadNumbers(const std::string& path) {
  std::ifstream in(path);
  if (!in.good()) throw std::runtime_error("cannot read " + path + " (shared/data beside the checkout)");
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::vector<double> row;
    double v;
    while (words >> v) row.push_back(v);
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

struct MertonView {
  std::vector<Correspondence> pairs;
  Mat34d P;  // in our pixel convention
};

inline MertonView LoadView(int view) {
  MertonView result;
  const auto points = ReadNumbers(kMerton + "3D/p3d");
  const auto corners = ReadNumbers(kMerton + fmt::format("2D/{:03d}.corners", view));
  const auto p = ReadNumbers(kMerton + fmt::format("2D/{:03d}.P", view));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) result.P(r, c) = p[r][c];
  }
  // Shift the pixel origin by +0.5: P' = [[1, 0, .5], [0, 1, .5], [0, 0, 1]] P.
  Mat3d shift = Mat3d::Identity();
  shift(0, 2) = shift(1, 2) = 0.5;
  result.P = shift * result.P;
  std::ifstream matches(kMerton + "2D/nview-corners");
  std::string line;
  size_t point_index = 0;
  while (std::getline(matches, line)) {
    std::istringstream words(line);
    std::string entry;
    for (int v = 1; v <= view; ++v) words >> entry;
    if (entry != "*" && !entry.empty()) {
      const auto& corner = corners.at(std::stoul(entry));
      const auto& point = points.at(point_index);
      Correspondence c;
      c.id = std::to_string(point_index);
      c.point_in_world = Vec3d(point[0], point[1], point[2]);
      c.pixel = Vec2d(corner[0] + 0.5, corner[1] + 0.5);
      result.pairs.push_back(c);
    }
    ++point_index;
  }
  return result;
}

}  // namespace shaderlamps::merton_data
