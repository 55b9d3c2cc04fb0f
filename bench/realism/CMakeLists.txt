# Compares a synthetic ego-rig dataset with an imported real recording (run.sh; docs/experiments/ego-rigs.md,
# "Ego rigs: realism against the real recordings").
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(radcam_realism_compare realism_compare.cc)
target_link_libraries(radcam_realism_compare PRIVATE radcam::core opencv_core opencv_imgproc
  opencv_imgcodecs radcam_warnings)
