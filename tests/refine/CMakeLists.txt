find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_executable(radcam_refine_tests refine_test.cc)
target_link_libraries(radcam_refine_tests PRIVATE radcam::refine opencv_imgproc GTest::gtest_main
  radcam_warnings radcam_test_code)
gtest_discover_tests(radcam_refine_tests DISCOVERY_TIMEOUT 60)

# The refinement on a station generated through real SUMO, OSMesa and the radar model (not in
# the sanitizer build, which leaves synth/ out).
if(TARGET radcam::synth)
  add_executable(radcam_refine_station_tests station_test.cc)
  target_link_libraries(radcam_refine_station_tests PRIVATE radcam::refine radcam::synth
    GTest::gtest_main radcam_warnings radcam_test_code)
  gtest_discover_tests(radcam_refine_station_tests DISCOVERY_TIMEOUT 60)
endif()
