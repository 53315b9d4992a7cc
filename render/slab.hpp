// What part of a scene a picture shows: its length scale, and the slab --slab T keeps (the
// renderer draws, and densa render counts, the same segments).
#pragma once

#include <cstddef>

#include "render/scene.hpp"

namespace densa::render {

// The length scale of the scene: the box, else the extent of what is drawn, else 1.
double scene_length(const ForceChainScene& scene);

// The slab of thickness `slab` (> 0) a picture keeps: |z - length/2| <= slab/2, length the
// scene's; slab = 0 keeps everything. A segment is in it when its midpoint is.
bool in_slab(double z, double slab, double length);
bool in_slab(const ChainSegment& s, double slab, double length);

// How many of the scene's segments a picture with this slab draws.
std::size_t segments_in_slab(const ForceChainScene& scene, double slab);

}  // namespace densa::render
