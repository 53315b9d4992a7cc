# Google Benchmark micro-benchmarks and the whole-run benchmark.
file(GLOB DENSA_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(DENSA_BENCH_SOURCES)
  add_executable(densa_microbench ${DENSA_BENCH_SOURCES})
  target_link_libraries(densa_microbench PRIVATE densa_app benchmark::benchmark
    benchmark::benchmark_main densa_warnings)
endif()
