add_executable(radcam_synth_tests synth_test.cc)
target_link_libraries(radcam_synth_tests PRIVATE radcam::synth GTest::gtest_main radcam_warnings
  radcam_test_code)
gtest_discover_tests(radcam_synth_tests DISCOVERY_TIMEOUT 60)

# Ego rigs through real SUMO, OSMesa and the radar model.
add_executable(radcam_ego_rig_tests ego_rig_test.cc)
target_link_libraries(radcam_ego_rig_tests PRIVATE radcam::synth radcam::sim GTest::gtest_main
  radcam_warnings radcam_test_code)
gtest_discover_tests(radcam_ego_rig_tests DISCOVERY_TIMEOUT 60)
