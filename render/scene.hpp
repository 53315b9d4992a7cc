// What a force-chain picture shows, independent of where it came from (a Frame of a running
// simulation or .vtu output): contact segments with their |F_c|, spheres, the sheared cell.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "io/frames.hpp"

namespace densa::render {

// One drawable piece of a contact: the whole centre-to-centre segment, or one of the two
// half-segments of a pair across a periodic / Lees–Edwards boundary.
struct ChainSegment {
  io::Vec3d from{};
  io::Vec3d to{};
  double force = 0.0;  // |F_c| of the contact
};

struct SphereGlyph {
  io::Vec3d centre{};
  double radius = 1.0;
  bool active = false;
};

struct ForceChainScene {
  std::vector<ChainSegment> segments;  // contacts only (no lubrication-only pairs)
  std::vector<SphereGlyph> spheres;    // may be empty
  double box_length = 0.0;             // cell [0, L)^3 ...
  double box_offset = 0.0;             // ... its top face (y = L) shifted by +offset in x
  double strain = 0.0;
  std::string label;  // parameter line for the title (φ, C_a, ...); may be empty
};

// The run parameters the title names; missing ones are left out.
struct TitleParameters {
  std::optional<double> phi;              // volume fraction
  std::optional<double> active_fraction;  // C_a
  std::optional<double> active_force;     // F_a
  std::optional<double> persistence;      // tau_p
  std::optional<double> friction;         // mu_p
};

// "φ = 0.55   C_a = 0.2   F_a = 0.5   τ_p = 1   μ_p = 1" (numbers as %g).
std::string parameter_label(const TitleParameters& p);

// The scene of an in-run snapshot: one segment per touching pair (io::contact_segments, so
// boundary-crossing pairs are split exactly as in contacts_*.vtu), |F_c| = |force|.
ForceChainScene scene_from_frame(const io::Frame& frame);

}  // namespace densa::render
