# The physics: particle store, box, neighbour lists, force kernels, integrator, observables.
file(GLOB DENSA_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(densa_engine STATIC ${DENSA_ENGINE_SOURCES})
target_include_directories(densa_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(densa_engine PUBLIC OpenMP::OpenMP_CXX PRIVATE densa_warnings)
