# The physics, by concept (ARCHITECTURE.md): state/, physics/, neighbors/, force_pass/, parallel/,
# observables/, and the Simulation that ties them together here.
file(GLOB_RECURSE DENSA_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(densa_engine STATIC ${DENSA_ENGINE_SOURCES})
target_include_directories(densa_engine PUBLIC ${PROJECT_SOURCE_DIR})
# libmvec: the 2-lane logarithm of engine/physics/batch_log.hpp (glibc on x86-64).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(DENSA_MVEC mvec)
endif()
# Eigen: the stress tensor and the least-squares fit of the observables (ARCHITECTURE.md, "Eigen").
target_link_libraries(densa_engine PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen ${DENSA_MVEC}
                      PRIVATE densa_warnings)
