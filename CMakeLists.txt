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

# The test files themselves (not the rooms they test) are built for build time, not run time:
# -O1 where the rooms get -O3 (a quarter less compile time on the test files measured), -O0 in the
# sanitizer build, whose instrumentation takes 1.6 times as long to compile at -O1 (measured).
add_library(radcam_test_code INTERFACE)
target_compile_options(radcam_test_code INTERFACE $<IF:$<CONFIG:Debug>,-O0,-O1>)

# RADCAM_SANITIZE: sanitizers for every target of this tree, e.g. "address,undefined"
# (./run test --sanitize builds build-asan/ with it; docs/hardening.md).
set(RADCAM_SANITIZE "" CACHE STRING "Sanitizers to build with (-fsanitize=...), e.g. address,undefined")
if(RADCAM_SANITIZE)
  add_compile_options(-fsanitize=${RADCAM_SANITIZE} -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=${RADCAM_SANITIZE} -fno-sanitize-recover=undefined)
endif()
# RADCAM_FUZZ: the libFuzzer targets of fuzz/ (clang only; ./run fuzz). The libraries they link
# get coverage instrumentation and ASan + UBSan; the fuzz executables add the libFuzzer main.
option(RADCAM_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
if(RADCAM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RADCAM_FUZZ needs clang (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# RADCAM_SKIP_ROOMS: rooms to leave out of this build tree (a list, e.g. "render;train").
set(RADCAM_SKIP_ROOMS "" CACHE STRING "Rooms to leave out of the build")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Imported targets are directory-scoped: find torch here so that train/, eval/ and their tests
# all see it (only they need it).
# The fuzz build needs it too, for the weight-file target (fuzz/model_weights_fuzzer.cc).
if(RADCAM_FUZZ OR NOT (train IN_LIST RADCAM_SKIP_ROOMS AND eval IN_LIST RADCAM_SKIP_ROOMS))
  find_package(Torch REQUIRED)
endif()
# The rooms, in dependency order (docs/architecture.md), and every folder of radcam's own code:
# the one list that the build and every guardrail (clang-format, the function-size ratchet,
# clang-tidy, Style.EveryCodeFolderIsListed) read. A room joins the build when its CMakeLists.txt
# exists.
set(RADCAM_ROOMS core formats radar_model refine render scenarios sim synth train eval study)
set(RADCAM_CODE_FOLDERS ${RADCAM_ROOMS} apps bench fuzz tests)
foreach(room ${RADCAM_ROOMS})
  if(NOT room IN_LIST RADCAM_SKIP_ROOMS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/CMakeLists.txt)
    add_subdirectory(${room})
  endif()
endforeach()
# The CLI links every room: a tree that skips one (the sanitizer and fuzz builds) has no radcam.
if(TARGET radcam_eval AND TARGET radcam_train AND TARGET radcam_synth AND TARGET radcam_study)
  add_subdirectory(apps)
else()
  message(STATUS "apps/ (the radcam CLI) left out: it needs every room (RADCAM_SKIP_ROOMS)")
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
# The fuzz targets (RADCAM_FUZZ) or, in every other build, their corpus replayed as tests.
if(RADCAM_FUZZ OR BUILD_TESTING)
  add_subdirectory(fuzz)
endif()
option(RADCAM_BENCH "Build the benchmarks (./run bench)" ON)
if(RADCAM_BENCH)
  add_subdirectory(bench)
endif()
