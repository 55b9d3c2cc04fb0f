# Studies as data: plan files (experiments/*.yaml) of radcam command lines, and the resumable
# runner behind radcam demo and radcam study. core only: the steps are child radcam processes.
add_library(radcam_study src/plan.cc src/runner.cc)
add_library(radcam::study ALIAS radcam_study)
target_include_directories(radcam_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radcam_study PUBLIC radcam::core PRIVATE radcam_warnings)
# The shipped plans (experiments/*.yaml at the repository's root).
target_compile_definitions(radcam_study PRIVATE RADCAM_EXPERIMENT_DIR="${PROJECT_SOURCE_DIR}/experiments")
