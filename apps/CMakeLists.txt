find_package(CLI11 CONFIG REQUIRED)

configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/radcam_version.h @ONLY)

add_executable(radcam main.cc scenario_command.cc)
target_include_directories(radcam PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(radcam PRIVATE radcam::scenarios radcam::core CLI11::CLI11 radcam_warnings)
# The README and ./run promise the CLI at build/radcam.
set_target_properties(radcam PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
