// Stand-ins for the GLX entry points the system GLEW calls from glewInit() (Debian's VTK 9.1
// loads GL through GLEW, built for GLX only). With no X display the real ones make glewInit
// fail ("GLEW could not be initialized"); ours hand out OSMesa's function pointers instead.
// They must be exported from a shared library (this file is part of densa_render_gl) so the
// dynamic linker finds them before libGLX's; in a static library they would be dropped.
//
// Consequence: GLX is taken over for the whole process. No real X window, vtkRenderWindow::New()
// or interactor may be used in a program that links densa_render.
#include <GL/osmesa.h>

#include <cstring>

#define DENSA_EXPORT extern "C" __attribute__((visibility("default")))

using GlProc = void (*)();

// GLEW fetches glXGetCurrentDisplay itself through glXGetProcAddressARB, and OSMesa answers
// every "gl..." name with a dispatch stub (returning 0 here), so GLX names must resolve to
// the stand-ins below; other GLX functions do not exist.
extern "C" GlProc densa_glx_stand_in(const char* name);

DENSA_EXPORT GlProc glXGetProcAddressARB(const unsigned char* name) {
  const char* n = reinterpret_cast<const char*>(name);
  if (std::strncmp(n, "glX", 3) == 0) return densa_glx_stand_in(n);
  return OSMesaGetProcAddress(n);
}

DENSA_EXPORT GlProc glXGetProcAddress(const unsigned char* name) {
  return glXGetProcAddressARB(name);
}

// GLEW only compares the display with NULL.
DENSA_EXPORT void* glXGetCurrentDisplay() {
  static int display_token = 0;
  return &display_token;
}

DENSA_EXPORT int glXQueryVersion(void* /*display*/, int* major, int* minor) {
  if (major) *major = 1;
  if (minor) *minor = 4;
  return 1;
}

DENSA_EXPORT const char* glXGetClientString(void* /*display*/, int /*name*/) { return ""; }

DENSA_EXPORT const char* glXQueryExtensionsString(void* /*display*/, int /*screen*/) { return ""; }

extern "C" GlProc densa_glx_stand_in(const char* name) {
  struct Entry {
    const char* name;
    GlProc proc;
  };
  static const Entry entries[] = {
      {"glXGetProcAddressARB", reinterpret_cast<GlProc>(&glXGetProcAddressARB)},
      {"glXGetProcAddress", reinterpret_cast<GlProc>(&glXGetProcAddress)},
      {"glXGetCurrentDisplay", reinterpret_cast<GlProc>(&glXGetCurrentDisplay)},
      {"glXQueryVersion", reinterpret_cast<GlProc>(&glXQueryVersion)},
      {"glXGetClientString", reinterpret_cast<GlProc>(&glXGetClientString)},
      {"glXQueryExtensionsString", reinterpret_cast<GlProc>(&glXQueryExtensionsString)},
  };
  for (const Entry& e : entries) {
    if (std::strcmp(e.name, name) == 0) return e.proc;
  }
  return nullptr;
}
