add_library(densa_render INTERFACE)
