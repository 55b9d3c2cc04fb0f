# OpenCV (calib3d, imgcodecs) is the independent reference for the file forms' tests.
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d imgcodecs)
find_package(nlohmann_json REQUIRED)
add_executable(radcam_formats_tests aimotive_import_test.cc export_nuscenes_test.cc
  extrinsic_file_test.cc import_test.cc nuscenes_import_test.cc registry_test.cc)
target_link_libraries(radcam_formats_tests PRIVATE radcam::formats GTest::gtest_main ${OpenCV_LIBS}
  nlohmann_json::nlohmann_json radcam_warnings radcam_test_code)
target_precompile_headers(radcam_formats_tests PRIVATE <gtest/gtest.h> <Eigen/Core>
  <Eigen/Geometry> <opencv2/core.hpp> <nlohmann/json.hpp>)
gtest_discover_tests(radcam_formats_tests DISCOVERY_TIMEOUT 60)
