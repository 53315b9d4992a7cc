// Particle stress (docs/model.md, "Stress and observables"), with r_ij the Lees–Edwards
// minimum-image separation:
//   sigma^c = -(1/V) sum_pairs r_ij (x) F_ij^c,   sigma^h = -(1/V) sum_pairs r_ij (x) F_ij^h,
//   sigma^R = -(1/V) sum_pairs r_ij (x) F_ij^R    (the double-layer repulsion),
//   sigma^d = (1/V) sum_i (20/3) pi eta a_i^3 E   (E_xy = E_yx = rate/2; the Einstein term),
//   sigma^a = -(1/V) sum_active dr_i (x) F^a_i    (the swim stress, reported apart, not in
//                                                   eta_r),
// F^a_i = F_a (e_i - <e>) the active force, dr_i the unwrapped displacement of i since its
// run began. Component [a][b] = -(1/V) sum r_a F_b for all five.
#pragma once

#include "engine/simulation.hpp"
#include "engine/vec3.hpp"

namespace densa::engine {

struct StressParts {
  Tensor3 contact;
  Tensor3 hydro;  // lubrication
  Tensor3 drag;   // one-body stresslet
  Tensor3 active;
  Tensor3 repulsion;  // the double-layer repulsion
};

StressParts compute_stress(const Simulation& sim);

}  // namespace densa::engine
