add_executable(radcam_bench_sampler sampler_bench.cc)
target_compile_definitions(radcam_bench_sampler PRIVATE RADCAM_BINARY="$<TARGET_FILE:radcam>")
target_link_libraries(radcam_bench_sampler PRIVATE radcam::train radcam::core radcam_warnings)
add_dependencies(radcam_bench_sampler radcam)
