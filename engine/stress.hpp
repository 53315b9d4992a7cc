// Particle stress (SPEC §2), with r_ij the Lees–Edwards minimum-image separation:
//   sigma^c = -(1/V) sum_pairs r_ij (x) F_ij^c,   sigma^h = -(1/V) sum_pairs r_ij (x) F_ij^h,
//   sigma^d = (1/V) sum_i (20/3) pi eta a_i^3 E   (E_xy = E_yx = rate/2; the Einstein term),
//   sigma^a = -(1/V) sum_i F_a e_i (x) r_i         (reported apart, not in eta_r).
// Component [a][b] = -(1/V) sum r_a F_b.
#pragma once

#include "engine/simulation.hpp"
#include "engine/vec3.hpp"

namespace densa::engine {

struct StressParts {
  Tensor3 contact;
  Tensor3 hydro;  // lubrication
  Tensor3 drag;   // one-body stresslet
  Tensor3 active;
};

StressParts compute_stress(const Simulation& sim);

}  // namespace densa::engine
