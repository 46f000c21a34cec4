#include "shaderlamps/pipeline/blend_job.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "shaderlamps/pipeline/example_projects_for_tests.h"

#include "shaderlamps/core/atomic_file.h"
#include "shaderlamps/core/csv.h"
#include "shaderlamps/image/image_io.h"

namespace shaderlamps {
namespace {

TEST(RunBlendJob, WallWithOccluderWritesWeightsAndTheFigure6Scanline) {
  const Project project = SmallExample("wall_occluder_2proj.json", 256);
  BlendJobOptions options;
  options.out_dir = std::string(SL_TEST_OUTPUT_DIR) + "/blend_job/wall";
  options.scanline_z = 0.15;
  const BlendJobReport report = RunBlendJob(project, options);
  ASSERT_EQ(report.projector_names.size(), 2u);
  for (const std::string& name : report.projector_names) {
    const ImageF weight = ReadExr(options.out_dir + "/weight_" + name + ".exr");
    EXPECT_EQ(weight.width(), 256);
    const Image16 png = ReadPng16(options.out_dir + "/weight_" + name + ".png");
    EXPECT_EQ(png.height(), weight.height());
    EXPECT_TRUE(std::filesystem::exists(options.out_dir + "/overlap_" + name + ".png"));
  }
  EXPECT_GT(report.overlap_pixels[0], 1000u);
  EXPECT_TRUE(std::filesystem::exists(options.out_dir + "/scanline.svg"));
  EXPECT_TRUE(std::filesystem::exists(options.out_dir + "/blend.json"));

  // The scanline: 4 methods x 2 projectors; where the wall is hit the weights sum to 1; the
  // paper's weights have no jump along it, the others jump at the occluder's shadows.
  const CsvTable table = ReadCsvFile(options.out_dir + "/scanline.csv");
  ASSERT_EQ(table.header.size(), 10u);
  std::vector<double> largest_step(4, 0.0), previous(8, std::nan(""));
  int on_surface = 0, lit = 0;
  double previous_y = std::nan("");
  for (const CsvRow& row : table.rows) {
    if (row.fields[1].empty()) {
      std::fill(previous.begin(), previous.end(), std::nan(""));
      continue;
    }
    ++on_surface;
    // Steps are compared along one surface only (the wall, or the occluder's front).
    const double y = table.GetDouble(row, 1);
    if (!(std::abs(y - previous_y) < 0.01)) std::fill(previous.begin(), previous.end(), std::nan(""));
    previous_y = y;
    lit += table.GetDouble(row, 2) + table.GetDouble(row, 3) > 0;
    for (int m = 0; m < 4; ++m) {
      const double a = table.GetDouble(row, 2 + 2 * m), b = table.GetDouble(row, 3 + 2 * m);
      const double sum = a + b;
      EXPECT_TRUE(std::abs(sum - 1.0) < 1e-9 || sum == 0.0) << "line " << row.line << " method " << m << ": " << sum;
      for (int k = 0; k < 2; ++k) {
        const double w = k == 0 ? a : b;
        if (std::isfinite(previous[2 * m + k])) largest_step[m] = std::max(largest_step[m], std::abs(w - previous[2 * m + k]));
        previous[2 * m + k] = w;
      }
    }
  }
  EXPECT_GT(on_surface, 300);
  EXPECT_GT(lit, 300);
  std::printf("largest step along the scanline: paper %.3f, hard %.3f, edge %.3f, angle %.3f\n",
              largest_step[0], largest_step[1], largest_step[2], largest_step[3]);
  EXPECT_LT(largest_step[0], 0.1);
  EXPECT_EQ(largest_step[1], 1.0);
  EXPECT_GT(largest_step[2], 0.3);
  EXPECT_GT(largest_step[3], 0.3);
}

TEST(RunBlendJob, UncalibratedProjectorIsAClearError) {
  Project project = SmallExample("vase_2proj.json", 256);
  project.projectors[1].proj_from_world.reset();
  project.file = "vase_2proj.json";
  try {
    BlendJobOptions options;
    options.out_dir = std::string(SL_TEST_OUTPUT_DIR) + "/blend_job/bad";
    RunBlendJob(project, options);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("projector 'right' has no intrinsics and pose yet"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace shaderlamps
