find_package(yaml-cpp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
find_package(ZLIB REQUIRED)

add_library(radcam_core
  src/camera.cc
  src/camera_effects.cc
  src/config.cc
  src/csv.cc
  src/dataset.cc
  src/file.cc
  src/flat_radar.cc
  src/decalibration.cc
  src/folder_lock.cc
  src/memory.cc
  src/png.cc
  src/projection.cc
  src/random.cc
  src/rigid.cc
  src/road.cc
  src/roadside.cc
  src/rotation.cc
  src/validator.cc
  src/world_state.cc
)
add_library(radcam::core ALIAS radcam_core)
target_include_directories(radcam_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Eigen types are part of core's interface, so Eigen is PUBLIC (header-only, no link cost).
# cv::Mat appears in the dataset API, so opencv_core is PUBLIC; image codecs stay PRIVATE.
target_link_libraries(radcam_core PUBLIC Eigen3::Eigen opencv_core PRIVATE yaml-cpp opencv_imgcodecs opencv_imgproc
  ZLIB::ZLIB radcam_warnings)
target_include_directories(radcam_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# Eigen, OpenCV's core and yaml-cpp take ~11 s to parse per translation unit on this project's
# 2-core machines: parse them once.
target_precompile_headers(radcam_core PRIVATE <Eigen/Core> <Eigen/Geometry> <opencv2/core.hpp>
  <yaml-cpp/yaml.h>)
