# The headless force-chain renderer (docs/rendering.md).
#
# Two libraries:
#   densa_render_gl  SHARED: the OSMesa context, the GLX stand-ins GLEW needs without a display
#                    (they must live in a shared library or the linker drops them), the VTK
#                    pipeline and PNG I/O. VTK's rendering modules and libOSMesa are PRIVATE
#                    to it, so no OpenGL/GLX library ever lands on an executable's link line.
#   densa_render     STATIC: scenes from io::Frame or from .vtu/.pvd output, the `render`
#                    subcommand. This is the target the app, tests and benchmarks link.

# --- densa_render_gl ---------------------------------------------------------------------------
add_library(densa_render_gl SHARED
  camera_placement.cpp
  colormap.cpp
  glx_shim.cpp
  gl_binding_check.cpp
  image.cpp
  offscreen_renderer.cpp
  overlay.cpp
  osmesa_context.cpp
  slab.cpp)
target_include_directories(densa_render_gl PUBLIC ${PROJECT_SOURCE_DIR})
# libOSMesa first: its gl* entry points must win over glvnd's libOpenGL/libGL, which VTK's
# libraries pull in indirectly. Never OpenGL::GL / -lGL / -lOpenGL here.
target_link_libraries(densa_render_gl
  PRIVATE PkgConfig::OSMESA ${VTK_LIBRARIES} fmt::fmt ${CMAKE_DL_LIBS} densa_warnings)
set_target_properties(densa_render_gl PROPERTIES
  CXX_VISIBILITY_PRESET default
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# VTK's object factories (vtkRenderer::New() -> vtkOpenGLRenderer, FreeType text, ...). The
# generated static initialisers live in this shared library's translation units and run when
# it is loaded, so every program linking densa_render gets them without per-target setup.
vtk_module_autoinit(TARGETS densa_render_gl MODULES ${VTK_LIBRARIES})

# --- densa_render ------------------------------------------------------------------------------
add_library(densa_render STATIC
  load_scene.cpp
  render_options.cpp
  render_command.cpp
  scene.cpp)
target_include_directories(densa_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(densa_render
  PUBLIC densa_render_gl densa_io CLI11::CLI11
  PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML nlohmann_json::nlohmann_json fmt::fmt
    densa_warnings)

# libOSMesa must be a direct (first) dependency of every executable that renders, so that the
# process-wide lookup of glClear & co. finds OSMesa before glvnd. The toolchain links with
# --as-needed, which would drop an unreferenced library, hence the explicit --no-as-needed.
# LINK_OPTIONS come before the objects on the link line, so libOSMesa is the first DT_NEEDED.
list(GET OSMESA_LINK_LIBRARIES 0 DENSA_OSMESA_LIBRARY)
target_link_options(densa_render INTERFACE
  "LINKER:--push-state,--no-as-needed,${DENSA_OSMESA_LIBRARY},--pop-state")
