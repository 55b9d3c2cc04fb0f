find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
add_executable(radcam_bench_render bench_render.cc default_scene.cc)
target_link_libraries(radcam_bench_render PRIVATE radcam::render opencv_core opencv_imgcodecs
  radcam_warnings)
# Writes the preview images of docs/images/ (docs/renderer.md).
add_executable(radcam_render_previews render_previews.cc default_scene.cc)
target_link_libraries(radcam_render_previews PRIVATE radcam::render opencv_core opencv_imgcodecs
  radcam_warnings)
