find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(radcam_render_tests
  distortion_map_test.cc
  effects_test.cc
  ground_composite_test.cc
  meshes_test.cc
  obj_mesh_test.cc
  render_options_test.cc
  renderer_test.cc
)
# The tests reach the renderer's internal (GL-free) helpers in render/src as well.
target_include_directories(radcam_render_tests PRIVATE ${PROJECT_SOURCE_DIR}/render/src)
target_link_libraries(radcam_render_tests PRIVATE radcam::render GTest::gtest_main opencv_core
  opencv_imgproc opencv_imgcodecs radcam_warnings radcam_test_code)
target_precompile_headers(radcam_render_tests PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>
  <opencv2/core.hpp>)
gtest_discover_tests(radcam_render_tests DISCOVERY_TIMEOUT 60)
