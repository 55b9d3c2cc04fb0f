# The scenario schema and the built-in scenario files (*.yaml beside this file).
add_library(radcam_scenarios src/scenario.cc)
add_library(radcam::scenarios ALIAS radcam_scenarios)
target_include_directories(radcam_scenarios PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(radcam_scenarios PRIVATE
  RADCAM_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(radcam_scenarios PUBLIC radcam::core radcam::radar_model PRIVATE radcam_warnings)
