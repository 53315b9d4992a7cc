#include "render/slab.hpp"

#include <algorithm>
#include <cmath>

namespace densa::render {

double scene_length(const ForceChainScene& scene) {
  if (scene.box_length > 0.0) return scene.box_length;
  double extent = 0.0;
  for (const auto& s : scene.segments) {
    for (int a = 0; a < 3; ++a) extent = std::max({extent, std::abs(s.from[a]), std::abs(s.to[a])});
  }
  for (const auto& g : scene.spheres) {
    for (int a = 0; a < 3; ++a) extent = std::max(extent, std::abs(g.centre[a]) + g.radius);
  }
  return extent > 0.0 ? extent : 1.0;
}

bool in_slab(double z, double slab, double length) {
  return !(slab > 0.0) || std::abs(z - 0.5 * length) <= 0.5 * slab;
}

bool in_slab(const ChainSegment& s, double slab, double length) {
  return in_slab(0.5 * (s.from[2] + s.to[2]), slab, length);
}

std::size_t segments_in_slab(const ForceChainScene& scene, double slab) {
  const double length = scene_length(scene);
  return static_cast<std::size_t>(
      std::count_if(scene.segments.begin(), scene.segments.end(),
                    [&](const ChainSegment& s) { return in_slab(s, slab, length); }));
}

}  // namespace densa::render
