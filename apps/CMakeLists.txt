find_package(CLI11 CONFIG REQUIRED)

configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/radcam_version.h @ONLY)

find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
# Two executables (learn_commands.h): radcam, the commands that need no libtorch, which hands
# the others to radcam-learn beside it, so that generating, importing and exporting do not pay
# libtorch's start-up.
add_executable(radcam main.cc run_cli.cc demo_command.cc export_command.cc formats_command.cc
  generate_command.cc import_command.cc progress.cc scenario_command.cc study_command.cc)
add_executable(radcam-learn learn_main.cc run_cli.cc calibrate_command.cc compare_command.cc
  eval_command.cc inspect_command.cc models_command.cc score_command.cc
  train_command.cc)
foreach(exe radcam radcam-learn)
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
  # CLI11 (header-only in Debian) alone takes ~13 s to parse per translation unit, and every
  # command's file includes it: parse it, and the other large headers, once.
  target_precompile_headers(${exe} PRIVATE <CLI/CLI.hpp> <Eigen/Core> <Eigen/Geometry>
    <opencv2/core.hpp> <nlohmann/json.hpp>)
  target_link_libraries(${exe} PRIVATE radcam::synth radcam::sim radcam::render radcam::radar_model
    radcam::scenarios radcam::formats radcam::study radcam::core CLI11::CLI11 Threads::Threads
    nlohmann_json::nlohmann_json opencv_imgproc opencv_imgcodecs radcam_warnings)
  # The README and ./run promise the CLI at build/radcam; radcam-learn must be beside it.
  set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endforeach()
target_link_libraries(radcam-learn PRIVATE radcam::eval radcam::train)
# Building radcam builds what it hands its commands to.
add_dependencies(radcam radcam-learn)
