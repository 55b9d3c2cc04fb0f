add_executable(radcam_bench_sim sim_bench.cc)
target_link_libraries(radcam_bench_sim PRIVATE radcam::sim radcam_warnings)
