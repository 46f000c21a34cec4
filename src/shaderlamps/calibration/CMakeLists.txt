sl_add_module(
  NAME calibration
  SOURCES calibrate.cc correspondence.cc dlt.cc refine.cc synthetic.cc
  DEPS shaderlamps_core shaderlamps_geometry Eigen3::Eigen Ceres::ceres
  TESTS calibrate_test.cc correspondence_test.cc dlt_test.cc merton_test.cc
        opencv_comparison_test.cc refine_test.cc
  TEST_DEPS sl_opencv_calib3d
)
