# Benchmarks print figures and ratios and assert nothing. Each *_bench.cpp is one
# program; those that use Google Benchmark define their own BENCHMARK_MAIN().
file(GLOB MLT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${MLT_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mlt benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE MLT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MLT_BINARY_DIR="${PROJECT_BINARY_DIR}")
endforeach()
# The ray casting benchmark measures the renderer against raw Embree.
if(TARGET raycast_bench)
  target_link_libraries(raycast_bench PRIVATE embree)
endif()
target_link_libraries(media_bench PRIVATE OpenVDB::openvdb)
