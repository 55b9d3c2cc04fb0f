find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d calib3d)
add_library(radcam_refine src/refine.cc src/motion_pan.cc src/verticals.cc)
add_library(radcam::refine ALIAS radcam_refine)
target_include_directories(radcam_refine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# core only, and OpenCV's image processing, features and geometry: no torch, no GL
# (docs/architecture.md).
target_link_libraries(radcam_refine PUBLIC radcam::core PRIVATE opencv_imgproc opencv_features2d
  opencv_calib3d radcam_warnings)
