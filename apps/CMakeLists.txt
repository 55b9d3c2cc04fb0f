find_package(CLI11 CONFIG REQUIRED)

configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/radcam_version.h @ONLY)

find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(radcam main.cc calibrate_command.cc compare_command.cc demo.cc demo_command.cc eval_command.cc export_command.cc generate_command.cc import_command.cc inspect_command.cc models_command.cc progress.cc formats_command.cc scenario_command.cc score_command.cc
  train_command.cc)
target_include_directories(radcam PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
# CLI11 (header-only in Debian) alone takes ~13 s to parse per translation unit, and every
# command's file includes it: parse it, and the other large headers, once.
target_precompile_headers(radcam PRIVATE <CLI/CLI.hpp> <Eigen/Core> <Eigen/Geometry>
  <opencv2/core.hpp> <nlohmann/json.hpp>)
target_link_libraries(radcam PRIVATE radcam::eval radcam::train radcam::synth radcam::sim radcam::render radcam::radar_model radcam::scenarios
  radcam::formats radcam::core CLI11::CLI11 Threads::Threads nlohmann_json::nlohmann_json opencv_imgproc opencv_imgcodecs
  radcam_warnings)
# The README and ./run promise the CLI at build/radcam.
set_target_properties(radcam PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
