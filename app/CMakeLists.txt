# The command-line entry point: `densa run|resume|render|bench`.
file(GLOB DENSA_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER DENSA_APP_SOURCES EXCLUDE REGEX "main\\.cpp$")
add_library(densa_app STATIC ${DENSA_APP_SOURCES})
target_include_directories(densa_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(densa_app PUBLIC densa_io densa_render CLI11::CLI11 fmt::fmt
  PRIVATE densa_warnings)
add_executable(densa main.cpp)
target_link_libraries(densa PRIVATE densa_app densa_warnings)
set_target_properties(densa PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
