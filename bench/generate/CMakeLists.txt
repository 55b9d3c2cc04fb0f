add_executable(radcam_bench_generate generate_bench.cc)
target_compile_definitions(radcam_bench_generate PRIVATE RADCAM_BINARY="$<TARGET_FILE:radcam>")
target_link_libraries(radcam_bench_generate PRIVATE radcam::sim radcam::render radcam::radar_model
  radcam::scenarios radcam::core radcam_warnings)
add_dependencies(radcam_bench_generate radcam)
