add_executable(radcam_bench_refine refine_bench.cc)
target_link_libraries(radcam_bench_refine PRIVATE radcam::refine radcam::core radcam_warnings)
