add_executable(radcam_sim_tests traffic_simulation_test.cc)
target_include_directories(radcam_sim_tests SYSTEM PRIVATE ${SUMO_INCLUDE_DIR})
target_link_libraries(radcam_sim_tests PRIVATE radcam::sim ${SUMO_LIBRARY} GTest::gtest_main
  radcam_warnings radcam_test_code)
gtest_discover_tests(radcam_sim_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
