add_library(radcam_radar_model
  src/barriers.cc
  src/radar_model.cc
  src/radar_options.cc
)
add_library(radcam::radar_model ALIAS radcam_radar_model)
target_include_directories(radcam_radar_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# core only: no SUMO, no GL (docs/architecture.md).
target_link_libraries(radcam_radar_model PUBLIC radcam::core PRIVATE radcam_warnings)
