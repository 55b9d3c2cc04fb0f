# The OSMesa off-screen renderer (docs/renderer.md). Only this folder includes GL; OSMesa and
# OpenCV imgproc stay PRIVATE, OpenCV core is PUBLIC because the results are cv::Mat.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(OSMESA QUIET osmesa)
endif()
find_library(OSMESA_LIBRARY OSMesa HINTS ${OSMESA_LIBRARY_DIRS} REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h HINTS ${OSMESA_INCLUDE_DIRS} REQUIRED)
# Vehicle meshes from OBJ files (Debian libtinyobjloader-dev).
find_package(tinyobjloader CONFIG REQUIRED)

add_library(radcam_render
  src/distortion_map.cc
  src/effects.cc
  src/ground_composite.cc
  src/gl_context.cc
  src/meshes.cc
  src/obj_mesh.cc
  src/render_options.cc
  src/renderer.cc
)
add_library(radcam::render ALIAS radcam_render)
target_include_directories(radcam_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(radcam_render SYSTEM PRIVATE ${OSMESA_INCLUDE_DIR})
# Eigen and OpenCV's core: parsed once rather than per translation unit.
target_precompile_headers(radcam_render PRIVATE <Eigen/Core> <Eigen/Geometry> <opencv2/core.hpp>)
target_link_libraries(radcam_render
  PUBLIC radcam::core opencv_core
  PRIVATE ${OSMESA_LIBRARY} opencv_imgproc tinyobjloader::tinyobjloader radcam_warnings)
