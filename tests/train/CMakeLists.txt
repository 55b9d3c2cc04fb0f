add_executable(radcam_train_tests cascade_test.cc compute_test.cc feature_cache_test.cc network_test.cc process_group_test.cc
  sample_test.cc shipped_model_test.cc trainer_test.cc world_test.cc)
target_link_libraries(radcam_train_tests PRIVATE radcam::train GTest::gtest_main radcam_warnings)
# Share the library's precompiled torch header.
target_precompile_headers(radcam_train_tests REUSE_FROM radcam_train)
gtest_discover_tests(radcam_train_tests DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 300)
