// A reproducible random bidisperse packing at volume fraction phi (docs/model.md, "Dynamics").
// Random centres from the seed, then the radii are grown in ten stages from phi = 0.2 to full
// size (one stage, at full size, for phi <= 0.3). At each stage the overlaps are removed by FIRE
// (the fast inertial relaxation engine of Bitzek et al., PRL 97, 170201, 2006: unit masses and
// semi-implicit Euler steps from dt = 0.1; while the power F.v is positive the velocity is mixed
// towards the force by alpha (from 0.1), and after more than 5 such iterations in a row dt grows
// by 1.1 up to 0.5 and alpha shrinks by 0.99; when it is not, dt halves, alpha goes back to 0.1
// and the velocities are zeroed; no move is longer than a tenth of the skin), minimising
// the harmonic overlap energy E = sum delta^2 / 2: to 10 times the tolerance in at most 2000
// iterations, and at the last stage to max delta/a' <= the tolerance (1e-3) in at most 20 000.
// Volume fractions above max_packing_phi, and a packing that jams above the tolerance, are refused
// with an InputError.
#pragma once

#include "engine/parameters.hpp"
#include "engine/state/lees_edwards_box.hpp"
#include "engine/state/particle_store.hpp"

namespace densa::engine {

struct PackingResult {
  double box_length = 0.0;
  double max_overlap = 0.0;  // delta / a' after relaxation
  int iterations = 0;
};

// The densest volume fraction make_packing accepts. Measured with bench/packing_limit.sh for
// the default radii [1, 1.4] and fractions [0.5, 0.5]: at phi = 0.64 the packing reaches
// overlaps below 1e-3 a' for 10 of 10 seeds at N = 1000 and 8 of 10 at N = 500 (the other two
// jam at 1.5e-3 and 3.2e-3 a' and are refused), for every seed tried at 0.6375 and below; from
// 0.645 on nearly every packing jams (overlaps 1e-3 to 5e-2 a' at 0.645-0.66).
inline constexpr double max_packing_phi = 0.64;

// Box side for N spheres at volume fraction phi: sum 4/3 pi a_i^3 = phi L^3.
double box_length_for(const SystemParams& s);

// Fills radius, mass, inertia, id, type and position of `store`.
PackingResult make_packing(const SystemParams& s, ParticleStore& store,
                           double overlap_tolerance = 1e-3);

}  // namespace densa::engine
