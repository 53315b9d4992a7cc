// An 8-bit RGB picture in memory, rows from the top, and reading PNGs back (tests, checks).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/colormap.hpp"

namespace densa::render {

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, row 0 at the top

  // Pixel (x, y), y counted from the top; no bounds check beyond the vector's.
  Rgb8 at(int x, int y) const {
    const std::size_t k = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                           static_cast<std::size_t>(x)) *
                          3;
    return {rgb[k], rgb[k + 1], rgb[k + 2]};
  }
};

// Reads an 8-bit RGB or RGBA PNG (alpha dropped). Throws std::runtime_error naming the file.
RgbImage read_png(const std::string& path);

}  // namespace densa::render
