// Particle stress (docs/model.md, "Stress and observables"), with r_ij the Lees–Edwards
// minimum-image separation:
//   sigma^c = -(1/V) sum_pairs r_ij (x) F_ij^c,   sigma^h = -(1/V) sum_pairs r_ij (x) F_ij^h,
//   sigma^R = -(1/V) sum_pairs r_ij (x) F_ij^R    (the double-layer repulsion),
//   sigma^d = (1/V) sum_i (20/3) pi eta a_i^3 E   (E_xy = E_yx = rate/2; the Einstein term),
//   sigma^a = -(1/V) sum_active dr_i (x) F^a_i    (the swim stress, reported apart, not in
//                                                   eta_r),
// F^a_i = F_a (e_i - <e>) the active force, dr_i the unwrapped displacement of i since its
// run began. Component (a, b) = -(1/V) sum r_a F_b for all five.
#pragma once

#include <Eigen/Core>

#include "engine/simulation.hpp"
#include "engine/vec3.hpp"

namespace densa::engine {

// A stress tensor, indexed (a, b).
using Tensor3 = Eigen::Matrix3d;

struct StressParts {
  Tensor3 contact = Tensor3::Zero();
  Tensor3 hydro = Tensor3::Zero();  // lubrication
  Tensor3 drag = Tensor3::Zero();   // one-body stresslet
  Tensor3 active = Tensor3::Zero();
  Tensor3 repulsion = Tensor3::Zero();  // the double-layer repulsion
};

// P = -tr(sigma)/3, the diagonal summed (xx + yy) + zz: Eigen's trace() adds yy + zz first,
// which can round differently.
inline double pressure_of(const Tensor3& sigma) {
  return -(sigma(0, 0) + sigma(1, 1) + sigma(2, 2)) / 3.0;
}

StressParts compute_stress(const Simulation& sim);

}  // namespace densa::engine
