find_package(yaml-cpp REQUIRED)

add_library(radcam_core
  src/camera.cc
  src/config.cc
  src/decalibration.cc
  src/projection.cc
  src/random.cc
  src/rigid.cc
  src/road.cc
  src/rotation.cc
  src/world_state.cc
)
add_library(radcam::core ALIAS radcam_core)
target_include_directories(radcam_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Eigen types are part of core's interface, so Eigen is PUBLIC (header-only, no link cost).
target_link_libraries(radcam_core PUBLIC Eigen3::Eigen PRIVATE yaml-cpp radcam_warnings)
