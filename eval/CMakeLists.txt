# Evaluation: the paper's protocols, reports, pictures and regression thresholds.
find_package(nlohmann_json REQUIRED)
add_library(radcam_eval src/evaluate.cc src/statistics.cc src/test_frames.cc src/plots.cc src/report.cc
  src/calibrate.cc src/thresholds.cc src/compare.cc src/score.cc src/suite.cc)
add_library(radcam::eval ALIAS radcam_eval)
target_include_directories(radcam_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radcam_eval PUBLIC radcam::core radcam::formats radcam::refine PRIVATE radcam::train nlohmann_json::nlohmann_json
  opencv_imgproc opencv_imgcodecs radcam_warnings)
# The built-in suites of radcam score (suites/*.yaml at the repository's root).
target_compile_definitions(radcam_eval PRIVATE RADCAM_SUITE_DIR="${PROJECT_SOURCE_DIR}/suites")
