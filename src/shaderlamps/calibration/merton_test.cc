// Real calibration data: Oxford VGG "Merton College I" (../shared/data/merton). Two 1024x768
// views with ground-truth P; their pixel origin is the centre of the top-left pixel, so
// +0.5 converts to ours (and the given P is shifted the same way before comparing K).
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "shaderlamps/calibration/calibrate.h"
#include "shaderlamps/calibration/merton_test_data.h"
#include "shaderlamps/geometry/projection_matrix.h"

namespace shaderlamps {
namespace {

using merton_data::LoadView;
using merton_data::MertonView;

TEST(Merton, AllPairsReprojectBelowPointTwoPixelAndMatchTheGivenK) {
  const size_t expected_pairs[] = {575, 626};
  for (int view : {1, 2}) {
    const MertonView data = LoadView(view);
    EXPECT_EQ(data.pairs.size(), expected_pairs[view - 1]);
    CalibrationOptions options;
    options.inlier_threshold_px = 3.0;
    const CalibrationResult result = CalibrateProjector(data.pairs, 1024, 768, options);
    ASSERT_TRUE(result.report.success) << result.report.failure;
    EXPECT_LE(result.report.rms_px, 0.2) << "view " << view;
    const auto given = DecomposeProjectionMatrix(data.P);
    ASSERT_TRUE(given.has_value());
    const Mat3d K = result.camera->K();
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(K(r, c), given->K(r, c), 1.0) << "view " << view << " K(" << r << "," << c << ")";
    }
    // The given P itself, for reference.
    double sum2 = 0;
    for (const Correspondence& c : data.pairs) sum2 += (*ProjectWithMatrix(data.P, c.point_in_world) - c.pixel).squaredNorm();
    std::printf("view %d: %zu pairs, ours %.4f px RMS (%zu inliers), given P %.4f px RMS\n", view,
                data.pairs.size(), result.report.rms_px, result.report.num_inliers,
                std::sqrt(sum2 / data.pairs.size()));
  }
}

TEST(Merton, TwentyWellSpreadPairsGeneraliseToTheRest) {
  for (int view : {1, 2}) {
    const MertonView data = LoadView(view);
    // Well spread: the pair nearest to each cell centre of a 5 x 4 grid over the image.
    std::vector<char> chosen(data.pairs.size(), 0);
    std::vector<Correspondence> training, held_out;
    for (int gy = 0; gy < 4; ++gy) {
      for (int gx = 0; gx < 5; ++gx) {
        const Vec2d cell((gx + 0.5) * 1024 / 5, (gy + 0.5) * 768 / 4);
        size_t best = 0;
        double best_distance = 1e300;
        for (size_t i = 0; i < data.pairs.size(); ++i) {
          const double d = (data.pairs[i].pixel - cell).norm();
          if (!chosen[i] && d < best_distance) {
            best_distance = d;
            best = i;
          }
        }
        chosen[best] = 1;
      }
    }
    for (size_t i = 0; i < data.pairs.size(); ++i) (chosen[i] ? training : held_out).push_back(data.pairs[i]);
    ASSERT_EQ(training.size(), 20u);
    CalibrationOptions options;
    options.inlier_threshold_px = 3.0;
    const CalibrationResult result = CalibrateProjector(training, 1024, 768, options);
    ASSERT_TRUE(result.report.success) << result.report.failure;
    double sum2 = 0;
    for (const Correspondence& c : held_out) {
      const double e = ReprojectionError(*result.camera, *result.proj_from_world, c);
      sum2 += e * e;
    }
    const double held_out_rms = std::sqrt(sum2 / held_out.size());
    std::printf("view %d: 20 training pairs %.4f px RMS, %zu held-out pairs %.4f px RMS\n", view,
                result.report.rms_px, held_out.size(), held_out_rms);
    EXPECT_LE(held_out_rms, 0.3) << "view " << view;
  }
}

}  // namespace
}  // namespace shaderlamps
