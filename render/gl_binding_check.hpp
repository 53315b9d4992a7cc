// The start-up check that OpenGL calls reach OSMesa. VTK calls GL 1.x functions (glClear, ...)
// directly; they bind to whichever loaded library defines them first. If glvnd's libOpenGL /
// libGL comes before libOSMesa (an executable linked with OpenGL::GL, -lGL or -lOpenGL, or
// without libOSMesa as a direct dependency), those calls go to a dispatch table with no
// context and the process crashes inside VTK. We fail with a message instead.
#pragma once

namespace densa::render {

// Throws std::runtime_error explaining the link problem unless `process_gl_clear` (what the
// process resolves "glClear" to) is non-null and equals `osmesa_gl_clear` (libOSMesa's own).
void check_gl_binding(const void* process_gl_clear, const void* osmesa_gl_clear);

// The check for this process: dlsym(RTLD_DEFAULT, "glClear") against libOSMesa.so.8's.
void check_gl_binding();

}  // namespace densa::render
