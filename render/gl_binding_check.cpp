#include "render/gl_binding_check.hpp"

#include <dlfcn.h>

#include <stdexcept>
#include <string>

namespace densa::render {
namespace {

constexpr const char* osmesa_soname = "libOSMesa.so.8";

std::string library_of(const void* address) {
  Dl_info info{};
  if (address && dladdr(address, &info) && info.dli_fname) return info.dli_fname;
  return "nothing";
}

}  // namespace

void check_gl_binding(const void* process_gl_clear, const void* osmesa_gl_clear) {
  if (osmesa_gl_clear == nullptr) {
    throw std::runtime_error(std::string("cannot find glClear in ") + osmesa_soname +
                             " (is libosmesa6 installed?)");
  }
  if (process_gl_clear != osmesa_gl_clear) {
    throw std::runtime_error(
        "OpenGL calls in this process resolve to " + library_of(process_gl_clear) + ", not to " +
        osmesa_soname +
        ". The program must link libOSMesa directly and must not link OpenGL::GL, -lGL or "
        "-lOpenGL (link the densa_render target only; see docs/rendering.md).");
  }
}

void check_gl_binding() {
  void* handle = dlopen(osmesa_soname, RTLD_LAZY | RTLD_NOLOAD);
  if (!handle) handle = dlopen(osmesa_soname, RTLD_LAZY);
  if (!handle) {
    throw std::runtime_error(std::string("cannot load ") + osmesa_soname + ": " + dlerror());
  }
  const void* osmesa = dlsym(handle, "glClear");
  const void* process = dlsym(RTLD_DEFAULT, "glClear");
  dlclose(handle);
  check_gl_binding(process, osmesa);
}

}  // namespace densa::render
