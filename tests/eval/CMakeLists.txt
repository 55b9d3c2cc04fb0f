find_package(nlohmann_json REQUIRED)
add_executable(radcam_eval_tests eval_test.cc)
target_link_libraries(radcam_eval_tests PRIVATE radcam::eval radcam::train radcam::synth
  radcam::scenarios nlohmann_json::nlohmann_json
  GTest::gtest_main radcam_warnings)
gtest_discover_tests(radcam_eval_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
