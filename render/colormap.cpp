#include "render/colormap.hpp"

#include <algorithm>
#include <cmath>

namespace densa::render {
namespace {

// matplotlib inferno at t = 8/9, 7/9, ..., 0 (weak force -> strong force).
constexpr std::array<Rgb8, 9> control_points{{
    {0xf7, 0xd1, 0x3d},
    {0xfb, 0x9b, 0x06},
    {0xed, 0x69, 0x25},
    {0xcf, 0x44, 0x46},
    {0xa5, 0x2c, 0x60},
    {0x78, 0x1c, 0x6d},
    {0x4a, 0x0c, 0x6b},
    {0x1b, 0x0c, 0x41},
    {0x00, 0x00, 0x04},
}};

std::array<Rgb8, colormap_size> build_table() {
  std::array<Rgb8, colormap_size> table{};
  constexpr double segments = static_cast<double>(control_points.size() - 1);
  for (int k = 0; k < colormap_size; ++k) {
    const double t = static_cast<double>(k) / (colormap_size - 1) * segments;
    const auto lo = std::min(static_cast<std::size_t>(t), control_points.size() - 2);
    const double w = t - static_cast<double>(lo);
    for (std::size_t c = 0; c < 3; ++c) {
      const double v = (1.0 - w) * control_points[lo][c] + w * control_points[lo + 1][c];
      table[static_cast<std::size_t>(k)][c] = static_cast<std::uint8_t>(std::lround(v));
    }
  }
  return table;
}

const std::array<Rgb8, colormap_size>& table() {
  static const auto t = build_table();
  return t;
}

}  // namespace

Rgb8 colormap_entry(int k) {
  return table()[static_cast<std::size_t>(std::clamp(k, 0, colormap_size - 1))];
}

int colormap_index(double force, double cap) {
  if (!(cap > 0.0) || !(force > 0.0)) return force >= cap ? colormap_size - 1 : 0;
  const double scaled = force / cap * colormap_size;
  if (scaled >= colormap_size - 1) return colormap_size - 1;
  return static_cast<int>(scaled);
}

Rgb8 force_colour(double force, double cap) { return colormap_entry(colormap_index(force, cap)); }

}  // namespace densa::render
