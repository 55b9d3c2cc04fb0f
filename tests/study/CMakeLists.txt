# The runner test runs the radcam CLI, which a tree that skips rooms does not build.
if(NOT TARGET radcam)
  return()
endif()
add_executable(radcam_study_tests study_test.cc)
# The runner's steps are real radcam commands (generate, scenario): it needs the CLI built.
target_compile_definitions(radcam_study_tests PRIVATE RADCAM_BINARY="$<TARGET_FILE:radcam>")
target_link_libraries(radcam_study_tests PRIVATE radcam::study GTest::gtest_main radcam_warnings
  radcam_test_code)
# The plans' learning steps (train, eval, ...) are radcam-learn's, which radcam hands them to.
add_dependencies(radcam_study_tests radcam radcam-learn)
gtest_discover_tests(radcam_study_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
