// Projector calibration cost on one core: 20 fiducials (normalised DLT + Levenberg-Marquardt
// refinement, no RANSAC), and the full robust path with 30 % mis-clicks (RANSAC + robust and
// final refinement). Issue targets: under 2 ms and under 20 ms.
#include <benchmark/benchmark.h>

#include "shaderlamps/calibration/calibrate.h"
#include "shaderlamps/calibration/dlt.h"
#include "shaderlamps/calibration/synthetic.h"

namespace shaderlamps {
namespace {

void BM_Calibrate20Fiducials(benchmark::State& state) {
  SyntheticRigOptions options;
  options.pixel_noise_px = 0.5;
  const SyntheticRig rig = MakeSyntheticRig(options);
  CalibrationOptions calibration;
  calibration.use_ransac = false;
  for (auto _ : state) {
    benchmark::DoNotOptimize(CalibrateProjector(rig.fiducials, 1024, 768, calibration));
  }
}
BENCHMARK(BM_Calibrate20Fiducials)->Unit(benchmark::kMillisecond);

void BM_Calibrate20FiducialsRansac30PercentOutliers(benchmark::State& state) {
  SyntheticRigOptions options;
  options.pixel_noise_px = 0.5;
  options.outlier_fraction = 0.3;
  const SyntheticRig rig = MakeSyntheticRig(options);
  for (auto _ : state) {
    benchmark::DoNotOptimize(CalibrateProjector(rig.fiducials, 1024, 768));
  }
}
BENCHMARK(BM_Calibrate20FiducialsRansac30PercentOutliers)->Unit(benchmark::kMillisecond);

void BM_Dlt20Fiducials(benchmark::State& state) {
  SyntheticRigOptions options;
  options.pixel_noise_px = 0.5;
  const SyntheticRig rig = MakeSyntheticRig(options);
  for (auto _ : state) benchmark::DoNotOptimize(EstimateProjectionMatrixDlt(rig.fiducials));
}
BENCHMARK(BM_Dlt20Fiducials)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace shaderlamps
