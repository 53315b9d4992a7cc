#include "render/osmesa_context.hpp"

#include <GL/osmesa.h>

#include <stdexcept>
#include <string>

namespace densa::render {

OsmesaContext::OsmesaContext(int width, int height) {
  context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!context_) throw std::runtime_error("OSMesaCreateContextExt failed");
  try {
    resize(width, height);
  } catch (...) {
    OSMesaDestroyContext(context_);
    throw;
  }
}

OsmesaContext::~OsmesaContext() {
  if (context_) OSMesaDestroyContext(context_);
}

void OsmesaContext::resize(int width, int height) {
  if (width <= 0 || height <= 0) {
    throw std::runtime_error("bad image size " + std::to_string(width) + "x" +
                             std::to_string(height));
  }
  buffer_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
  width_ = width;
  height_ = height;
  make_current();
}

void OsmesaContext::make_current() {
  if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_)) {
    throw std::runtime_error("OSMesaMakeCurrent failed for a " + std::to_string(width_) + "x" +
                             std::to_string(height_) + " buffer");
  }
}

bool OsmesaContext::is_current() const { return OSMesaGetCurrentContext() == context_; }

}  // namespace densa::render
