# One libFuzzer target per input parser (docs/hardening.md). With RADCAM_FUZZ=ON (clang, through
# ./run fuzz) each NAME_fuzzer.cc becomes radcam_fuzz_NAME; in every other build the same entry
# points are linked to replay_main.cc and replay fuzz/corpus/NAME/ (seeds and the inputs of past
# findings) as the CTest tests Fuzz.Replay.NAME.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)

set(RADCAM_FUZZERS dataset_yaml frames_csv radar_csv truth_csv import_pjlab import_kitti
  nuscenes_pcd import_nuscenes import_aimotive aimotive_radar extrinsic_yaml extrinsic_any model_card
  train_config suite)
if(TARGET radcam_scenarios)
  list(APPEND RADCAM_FUZZERS scenario)
endif()
if(TARGET radcam_study)
  list(APPEND RADCAM_FUZZERS study_plan)
endif()
# Weight files: libtorch's loader behind radcam's (the fuzz build compiles the two network files
# itself; a tree with train/ links it; the sanitizer tree has neither).
if(RADCAM_FUZZ OR TARGET radcam_train)
  list(APPEND RADCAM_FUZZERS model_weights)
endif()

add_library(radcam_fuzz_util STATIC fuzz_util.cc)
target_link_libraries(radcam_fuzz_util PUBLIC radcam::formats radcam::core opencv_core opencv_imgcodecs
  PRIVATE radcam_warnings)

if(NOT RADCAM_FUZZ)
  add_library(radcam_fuzz_replay_main STATIC replay_main.cc)
  target_link_libraries(radcam_fuzz_replay_main PRIVATE radcam_fuzz_util radcam_warnings
    radcam_test_code)
endif()

foreach(name ${RADCAM_FUZZERS})
  if(RADCAM_FUZZ)
    set(exe radcam_fuzz_${name})
    add_executable(${exe} ${name}_fuzzer.cc)
    target_compile_options(${exe} PRIVATE -fsanitize=fuzzer)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe radcam_fuzz_replay_${name})
    add_executable(${exe} ${name}_fuzzer.cc)
    target_link_libraries(${exe} PRIVATE radcam_fuzz_replay_main radcam_test_code)
    add_test(NAME Fuzz.Replay.${name} COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  endif()
  target_link_libraries(${exe} PRIVATE radcam_fuzz_util radcam_warnings)
  if(name STREQUAL "scenario")
    target_link_libraries(${exe} PRIVATE radcam::scenarios)
  elseif(name STREQUAL "study_plan")
    target_link_libraries(${exe} PRIVATE radcam::study)
  elseif(name STREQUAL "model_card")
    # The torch-free card reader only.
    target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/train/include)
    target_sources(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/train/src/model_card.cc)
  elseif(name STREQUAL "train_config")
    # The torch-free options and their checks (see train_config_fuzzer.cc).
    target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/train/include)
    target_sources(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/train/src/compute.cc
      ${PROJECT_SOURCE_DIR}/train/src/options.cc ${PROJECT_SOURCE_DIR}/train/src/sample.cc)
    find_package(OpenCV REQUIRED COMPONENTS imgproc)
    target_link_libraries(${exe} PRIVATE opencv_imgproc)
  elseif(name STREQUAL "model_weights")
    if(RADCAM_FUZZ)
      find_package(OpenMP REQUIRED)
      target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/train/include)
      target_sources(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/train/src/network.cc
        ${PROJECT_SOURCE_DIR}/train/src/batch_norm_relu6.cc
        ${PROJECT_SOURCE_DIR}/train/src/compute.cc ${PROJECT_SOURCE_DIR}/train/src/weights_archive.cc)
      set_source_files_properties(${PROJECT_SOURCE_DIR}/train/src/batch_norm_relu6.cc
        TARGET_DIRECTORY ${exe} PROPERTIES COMPILE_OPTIONS "${OpenMP_CXX_FLAGS}")
      target_link_libraries(${exe} PRIVATE ${TORCH_LIBRARIES} ${OpenMP_CXX_LIBRARIES})
    else()
      target_link_libraries(${exe} PRIVATE radcam::train)
    endif()
  elseif(name STREQUAL "suite")
    # The torch-free suite reader only (eval/src/suite.cc; score.cc needs torch).
    target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/eval/include)
    target_sources(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/eval/src/suite.cc)
    target_compile_definitions(${exe} PRIVATE RADCAM_SUITE_DIR="${PROJECT_SOURCE_DIR}/suites")
  endif()
endforeach()

# The planted-bug target of the script's own test (selftest_fuzzer.cc); no radcam code.
if(RADCAM_FUZZ)
  add_executable(radcam_fuzz_selftest selftest_fuzzer.cc)
  target_compile_options(radcam_fuzz_selftest PRIVATE -fsanitize=fuzzer)
  target_link_options(radcam_fuzz_selftest PRIVATE -fsanitize=fuzzer)
endif()
