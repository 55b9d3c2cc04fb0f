# File formats: the importers of recorded datasets (PJLab, KITTI radar / View-of-Delft, nuScenes,
# aiMotive), the exporters (KITTI radar, nuScenes tables, OpenLABEL) and the extrinsic's file
# forms (radcam, OpenCV, KITTI, ROS). core/ keeps the geometry, the configs and radcam's own
# dataset format, which every room needs; formats/ is what only the commands that cross into
# other tools' files need.
find_package(yaml-cpp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
# The importers read JSON calibration and table files; header-only.
find_package(nlohmann_json REQUIRED)

add_library(radcam_formats
  src/export.cc
  src/export_nuscenes.cc
  src/export_openlabel.cc
  src/extrinsic_file.cc
  src/import.cc
  src/registry.cc
)
add_library(radcam::formats ALIAS radcam_formats)
target_include_directories(radcam_formats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radcam_formats PUBLIC radcam::core PRIVATE yaml-cpp opencv_imgcodecs
  opencv_imgproc nlohmann_json::nlohmann_json radcam_warnings)
target_precompile_headers(radcam_formats PRIVATE <Eigen/Core> <Eigen/Geometry> <opencv2/core.hpp>
  <nlohmann/json.hpp> <yaml-cpp/yaml.h>)
