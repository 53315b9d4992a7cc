# Input and output: config, thermo, summary, checkpoint, VTK writers.
file(GLOB DENSA_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(densa_io STATIC ${DENSA_IO_SOURCES})
target_include_directories(densa_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(densa_io PUBLIC densa_engine tomlplusplus::tomlplusplus
  nlohmann_json::nlohmann_json fmt::fmt ZLIB::ZLIB VTK::CommonCore VTK::CommonDataModel
  VTK::IOXML VTK::IOCore PRIVATE densa_warnings)
target_compile_definitions(densa_io PUBLIC DENSA_VERSION="${PROJECT_VERSION}")
