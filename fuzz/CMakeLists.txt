# libFuzzer targets, one per reader of outside input (docs/reliability.md). Configure with
#   cmake --preset fuzz        (clang, DENSA_BUILD_FUZZ=ON, ASan + UBSan)
# and run e.g.  build-fuzz/fuzz/config_fuzzer -max_total_time=60 fuzz/corpus/config
# The libraries are built with -fsanitize=fuzzer-no-link (top-level CMakeLists.txt) so the
# fuzzer sees their coverage; only the targets link libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DENSA_BUILD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

function(densa_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} densa_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

densa_add_fuzzer(config_fuzzer densa_io)
densa_add_fuzzer(checkpoint_fuzzer densa_io)
densa_add_fuzzer(pvd_fuzzer densa_io)
densa_add_fuzzer(vtu_fuzzer densa_render VTK::CommonCore)
