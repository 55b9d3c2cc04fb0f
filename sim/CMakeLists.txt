# SUMO ships no CMake or pkg-config files: find its header folder and library directly.
find_path(SUMO_INCLUDE_DIR libsumo/Simulation.h REQUIRED)
find_library(SUMO_LIBRARY sumocpp REQUIRED)
find_program(NETCONVERT netconvert REQUIRED)

add_library(radcam_sim src/traffic_simulation.cc)
add_library(radcam::sim ALIAS radcam_sim)
target_include_directories(radcam_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(radcam_sim SYSTEM PRIVATE ${SUMO_INCLUDE_DIR})
target_link_libraries(radcam_sim PUBLIC radcam::scenarios radcam::core
  PRIVATE ${SUMO_LIBRARY} radcam_warnings)
