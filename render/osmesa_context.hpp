// An OSMesa (software, llvmpipe) OpenGL context drawing into a buffer we own: no display, no
// GPU. Internal to the renderer; one per OffscreenRenderer, used from one thread.
#pragma once

#include <vector>

struct osmesa_context;  // OSMesaContext from <GL/osmesa.h>

namespace densa::render {

class OsmesaContext {
 public:
  // Creates an RGBA context with a 24-bit depth buffer and makes it current on a
  // width x height buffer. Throws std::runtime_error if OSMesa cannot.
  OsmesaContext(int width, int height);
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  // Re-binds the context to a buffer of the new size.
  void resize(int width, int height);
  void make_current();
  bool is_current() const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  osmesa_context* context_ = nullptr;
  std::vector<unsigned char> buffer_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace densa::render
