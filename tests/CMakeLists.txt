find_package(GTest REQUIRED)
# OpenCV is the independent reference for the projection tests.
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d imgcodecs)
include(GoogleTest)

add_executable(radcam_core_tests
  core/camera_test.cc
  core/config_test.cc
  core/dataset_test.cc
  core/decalibration_test.cc
  core/file_test.cc
  core/flat_radar_test.cc
  core/folder_lock_test.cc
  core/png_test.cc
  core/projection_test.cc
  core/random_test.cc
  core/rigid_test.cc
  core/road_test.cc
  core/roadside_test.cc
  core/rotation_test.cc
  core/validator_test.cc
  core/world_state_test.cc
  testing/eigen_test.cc
)
find_package(nlohmann_json REQUIRED)
target_link_libraries(radcam_core_tests PRIVATE radcam::core GTest::gtest_main ${OpenCV_LIBS}
  nlohmann_json::nlohmann_json radcam_warnings radcam_test_code)
# GoogleTest, Eigen, OpenCV's core and nlohmann/json take ~12 s to parse per test file on this
# project's 2-core machines: parse them once per test executable.
target_precompile_headers(radcam_core_tests PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>
  <opencv2/core.hpp> <nlohmann/json.hpp>)
gtest_discover_tests(radcam_core_tests DISCOVERY_TIMEOUT 60)

# Each room's tests live in tests/ROOM/ with their own CMakeLists.txt and executable.
foreach(room formats radar_model refine render scenarios sim synth train eval study)
  if(NOT room IN_LIST RADCAM_SKIP_ROOMS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/CMakeLists.txt)
    add_subdirectory(${room})
  endif()
endforeach()

# A tree that skips rooms has no radcam CLI (see the root CMakeLists.txt).
if(TARGET radcam)
  add_test(NAME Cli.HelpVersionAndUsageErrors
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/cli_test.sh $<TARGET_FILE:radcam>)
  add_test(NAME Deps.RuntimeLibrariesComeFromDeclaredPackages
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_runtime_deps.sh ${PROJECT_SOURCE_DIR}/run
      $<TARGET_FILE:radcam> $<TARGET_FILE:radcam-learn> $<TARGET_FILE:radcam_core_tests>)
endif()
# libtorch (train/, eval/) calls whatever libblas.so.3 the alternatives system points at; the
# reference BLAS is an order of magnitude slower than OpenBLAS.
add_test(NAME Deps.BlasAlternativeIsOpenBlas
  COMMAND bash -c "blas=$(readlink -f \"$(ldconfig -p | awk '/libblas.so.3 /{print $NF; exit}')\"); echo \"libblas.so.3 -> $blas\"; [[ $blas == *openblas* ]]")

# The code stays clang-formatted (.clang-format at the root).
set(RADCAM_SOURCE_GLOBS)
foreach(folder ${RADCAM_CODE_FOLDERS})
  list(APPEND RADCAM_SOURCE_GLOBS ${PROJECT_SOURCE_DIR}/${folder}/*.cc
    ${PROJECT_SOURCE_DIR}/${folder}/*.h)
endforeach()
file(GLOB_RECURSE RADCAM_SOURCES CONFIGURE_DEPENDS ${RADCAM_SOURCE_GLOBS})
# The function-size ratchet (tests/function_size.py): at most 150 lines and 7 parameters, except
# the functions of tests/function_size_allowlist.txt, which may shrink but not grow.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME Style.FunctionSize
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/function_size.py ${PROJECT_SOURCE_DIR}
      --folders "${RADCAM_CODE_FOLDERS}")
  # A folder of C++ sources that no list names would escape every guardrail.
  add_test(NAME Style.EveryCodeFolderIsListed
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/code_folders_test.py
      ${PROJECT_SOURCE_DIR} "${RADCAM_CODE_FOLDERS}")
  # Relative links and anchors of the markdown resolve (docs move; a stale link misleads).
  add_test(NAME Style.DocLinksResolve
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/doc_links_test.py ${PROJECT_SOURCE_DIR})
  add_test(NAME Style.FunctionSizeFindsEveryKindOfDefinition
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/function_size_test.py
      ${CMAKE_CURRENT_SOURCE_DIR})
endif()
# The same ratchet through clang-tidy (.clang-tidy) over the rooms that do not parse libtorch
# (tests/clang_tidy.py): a cross-check of Style.FunctionSize, off by default because it parses
# every file again (about 4 min of a 2-core machine's test time).
option(RADCAM_CLANG_TIDY "Add the Style.ClangTidy cross-check of the function-size ratchet" OFF)
find_program(CLANG_TIDY clang-tidy)
if(RADCAM_CLANG_TIDY AND Python3_Interpreter_FOUND AND CLANG_TIDY AND CMAKE_EXPORT_COMPILE_COMMANDS)
  add_test(NAME Style.ClangTidy
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/clang_tidy.py ${PROJECT_SOURCE_DIR}
      ${PROJECT_BINARY_DIR} ${CLANG_TIDY} "${RADCAM_CODE_FOLDERS}")
  set_tests_properties(Style.ClangTidy PROPERTIES TIMEOUT 900 COST 25)
endif()
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME Style.ClangFormat COMMAND ${CLANG_FORMAT} --dry-run --Werror ${RADCAM_SOURCES})
endif()

# The radcam binary end to end: generate (SUMO + OSMesa + radar), import, inspect.
if(TARGET radcam)
  find_package(nlohmann_json REQUIRED)
  add_executable(radcam_apps_tests apps/distributed_test.cc apps/export_test.cc apps/generate_test.cc
    apps/import_test.cc apps/inspect_test.cc apps/score_test.cc)
  target_compile_definitions(radcam_apps_tests PRIVATE RADCAM_BINARY="$<TARGET_FILE:radcam>"
    KITTI_READER="${CMAKE_CURRENT_SOURCE_DIR}/apps/kitti_reader.py"
    NUSCENES_READER="${CMAKE_CURRENT_SOURCE_DIR}/apps/nuscenes_reader.py"
    OPENLABEL_READER="${CMAKE_CURRENT_SOURCE_DIR}/apps/openlabel_reader.py"
    OPENLABEL_VALIDATOR="${CMAKE_CURRENT_SOURCE_DIR}/apps/validate_openlabel.py"
    OPENLABEL_SCHEMA="${CMAKE_CURRENT_SOURCE_DIR}/data/openlabel_json_schema-v1.0.0.json"
    JUNIT_SCHEMA="${CMAKE_CURRENT_SOURCE_DIR}/data/JUnit.xsd"
    EXAMPLE_CALIBRATOR="${PROJECT_SOURCE_DIR}/examples/edge_calibrator.py")
  target_link_libraries(radcam_apps_tests PRIVATE radcam::scenarios radcam::formats radcam::core ${OpenCV_LIBS}
    opencv_imgcodecs opencv_calib3d nlohmann_json::nlohmann_json GTest::gtest_main radcam_warnings
    radcam_test_code)
  target_precompile_headers(radcam_apps_tests PRIVATE <gtest/gtest.h> <opencv2/core.hpp>
    <nlohmann/json.hpp>)
  add_dependencies(radcam_apps_tests radcam)
  gtest_discover_tests(radcam_apps_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  add_test(NAME Demo.QuickPlanWritesTheIndexAndResumes
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/demo_test.sh $<TARGET_FILE:radcam>)
  # COST (seconds, about): a fresh clone has no timings for ctest to order by, and the longest
  # tests started last would finish alone on one core. TIMEOUT guards a hang: on a fresh clone's
  # ctest the demo took 224 s beside the other tests, and more on a busier machine.
  set_tests_properties(Demo.QuickPlanWritesTheIndexAndResumes PROPERTIES TIMEOUT 600 COST 120)
endif()

# ./run fuzz itself (tests/fuzz/run_fuzz_test.sh): findings make it fail. Builds the planted-bug
# target with clang in a scratch tree; skipped (77) without clang and libFuzzer (./run deps
# --fuzz). Not in the sanitizer tree: it builds its own instrumented one.
if(NOT RADCAM_SANITIZE)
  add_test(NAME Fuzz.ScriptFailsOnFindings
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz_test.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(Fuzz.ScriptFailsOnFindings PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77
    COST 30)
endif()

# Slurm for real (tests/deploy/slurm_test.sh): a single-node cluster on this machine runs
# deploy/slurm/generate.sbatch and train.sbatch. Needs root and Slurm's packages; skipped (77)
# with the reason otherwise.
if(TARGET radcam)
  add_test(NAME Deploy.SlurmRunsTheGenerateArrayAndDistributedTraining
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/slurm_test.sh $<TARGET_FILE:radcam>
      ${PROJECT_SOURCE_DIR})
  set_tests_properties(Deploy.SlurmRunsTheGenerateArrayAndDistributedTraining PROPERTIES
    TIMEOUT 600 SKIP_RETURN_CODE 77 COST 40)
endif()

# The Kubernetes manifests and the Containerfile, read for the fields a distributed run needs.
find_package(yaml-cpp REQUIRED)
add_executable(radcam_deploy_tests deploy/manifest_test.cc)
target_compile_definitions(radcam_deploy_tests PRIVATE RADCAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(radcam_deploy_tests PRIVATE yaml-cpp GTest::gtest_main radcam_warnings
  radcam_test_code)
gtest_discover_tests(radcam_deploy_tests DISCOVERY_TIMEOUT 60)
