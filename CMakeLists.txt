cmake_minimum_required(VERSION 3.25)
project(radcam VERSION 0.1.0 LANGUAGES CXX
  DESCRIPTION "Targetless radar-camera calibration with synthetic data")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Warnings are per target (radcam_warnings) so third-party code is not held to them.
add_library(radcam_warnings INTERFACE)
target_compile_options(radcam_warnings INTERFACE -Wall -Wextra)
option(RADCAM_WERROR "Treat warnings as errors" OFF)
if(RADCAM_WERROR)
  target_compile_options(radcam_warnings INTERFACE -Werror)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Imported targets are directory-scoped: find torch here so that train/, eval/ and their tests
# all see it.
find_package(Torch REQUIRED)

# RADCAM_SKIP_ROOMS: rooms to leave out of this build tree (a list, e.g. "render;train").
set(RADCAM_SKIP_ROOMS "" CACHE STRING "Rooms to leave out of the build")
# The rooms, in dependency order (../shared/design/architecture.md). A room joins the build when
# its CMakeLists.txt exists.
foreach(room core radar_model render scenarios sim train eval)
  if(NOT room IN_LIST RADCAM_SKIP_ROOMS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/CMakeLists.txt)
    add_subdirectory(${room})
  endif()
endforeach()
add_subdirectory(apps)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
option(RADCAM_BENCH "Build the benchmarks (./run bench)" ON)
if(RADCAM_BENCH)
  add_subdirectory(bench)
endif()
