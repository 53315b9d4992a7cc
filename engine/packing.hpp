// A reproducible random bidisperse packing at volume fraction phi (SPEC §1 "Initial state").
// Random centres, then the radii are grown in stages from a dilute start to full size while a
// Jacobi relaxation of the harmonic overlap energy E = sum delta^2 / 2 removes the overlaps
// (each step moves particle i by 0.4 * sum_j delta_ij n_ij). Works up to random close packing
// (~0.64); above, the overlaps cannot be removed and an InputError says so.
#pragma once

#include "engine/lees_edwards_box.hpp"
#include "engine/parameters.hpp"
#include "engine/particle_store.hpp"

namespace densa::engine {

struct PackingResult {
  double box_length = 0.0;
  double max_overlap = 0.0;  // delta / a' after relaxation
  int iterations = 0;
};

// Box side for N spheres at volume fraction phi: sum 4/3 pi a_i^3 = phi L^3.
double box_length_for(const SystemParams& s);

// Fills radius, mass, inertia, id, type and position of `store`.
PackingResult make_packing(const SystemParams& s, ParticleStore& store,
                           double overlap_tolerance = 1e-3);

}  // namespace densa::engine
