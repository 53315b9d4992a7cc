# Google Benchmark micro-benchmarks and the whole-run benchmark.
file(GLOB DENSA_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(DENSA_BENCH_SOURCES)
  add_executable(densa_microbench ${DENSA_BENCH_SOURCES})
  target_link_libraries(densa_microbench PRIVATE densa_app benchmark::benchmark
    benchmark::benchmark_main densa_warnings)
endif()
# The micro-benchmarks still run: each force kernel, the particle pass, the drift and a step at
# N = 10^3, as briefly as Google Benchmark allows: a kernel benchmark that crashes, aborts or is no
# longer found fails the suite.
if(DENSA_BENCH_SOURCES AND DENSA_BUILD_TESTS)
  add_test(NAME Microbench.KernelsAndAStepRun
           COMMAND densa_microbench --benchmark_min_time=0.001
                   "--benchmark_filter=BM_(PairImages|PairResistances|PairGeometry|SurfaceVelocity|LubricationForce|ContactForce)/1000/56|BM_(RunDirection|TumbleDirection)|BM_ParticlePass/(unobserved|observed)/1000/56|BM_Drift/1000/56|BM_Step/full/1000/56")
  # A filter that matches nothing exits with 0 too.
  set_tests_properties(Microbench.KernelsAndAStepRun PROPERTIES
                       FAIL_REGULAR_EXPRESSION "Failed to match any benchmarks")
endif()
