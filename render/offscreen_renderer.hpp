// Draws force-chain scenes into PNGs without a display: OSMesa (llvmpipe) under a
// vtkGenericOpenGLRenderWindow (docs/rendering.md). One renderer owns one GL context and
// one VTK pipeline and is reused across frames; all its work happens on the calling thread,
// and it must not run concurrently with the OpenMP force loop (llvmpipe has its own threads).
#pragma once

#include <array>
#include <memory>
#include <string>

#include "io/frames.hpp"
#include "render/image.hpp"
#include "render/render_options.hpp"
#include "render/scene.hpp"

namespace densa::render {

class OffscreenRenderer {
 public:
  // Checks that OpenGL binds to OSMesa (check_gl_binding) and creates the context.
  // Throws std::runtime_error on failure.
  explicit OffscreenRenderer(int width = 1600, int height = 1200);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Draws `scene`; the picture has options.width x options.height pixels (the context is
  // resized when they change).
  RgbImage render(const ForceChainScene& scene, const RenderOptions& options);

  // Draws `scene` and writes it as PNG (compression level 1). Throws std::runtime_error
  // naming the file if it cannot be written.
  void render_png(const ForceChainScene& scene, const RenderOptions& options,
                  const std::string& png_path);

  // Where world point p lands in the last picture: (x, y) in pixels, y from the top, so the
  // pixel is (floor(x), floor(y)).
  std::array<double, 2> world_to_pixel(const io::Vec3d& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace densa::render
