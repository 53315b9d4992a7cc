// Turns a contact list into drawable segments that never span the box (docs/paraview.md, "The
// periodic picture"): a pair across a periodic or Lees–Edwards boundary becomes two
// half-segments, each from a centre towards the other's image. Used by the VTK writer and the
// renderer so both draw the same network.
#pragma once

#include <vector>

#include "io/frames.hpp"

namespace densa::io {

struct Segment {
  Vec3d from;
  Vec3d to;
  std::size_t contact;  // index into the ContactFrame
};

// A pair is split when |(p_i - p_j) - separation| > tolerance * |separation|.
std::vector<Segment> contact_segments(const ContactFrame& contacts, bool include_lubrication);

}  // namespace densa::io
