# Benchmarks print figures and never assert times. Each lives in bench/NAME/ with its own
# CMakeLists.txt defining an executable named radcam_bench_NAME; `./run bench` runs them all.
file(GLOB bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${bench_dirs})
  get_filename_component(name ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT name IN_LIST RADCAM_SKIP_ROOMS)
    add_subdirectory(${dir})
  endif()
endforeach()
