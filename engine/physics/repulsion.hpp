// The electrostatic (double-layer) repulsion between two surfaces (docs/model.md, "Forces"), as
// in the shear-thickening model of Mari, Seto, Morris & Denn (J. Rheol. 58, 1693, 2014) and its
// code LF-DEM:
//   F_R = F_R0 (a_i a_j / (a_i + a_j)) / a_s  e^(-h/lambda) n   for 0 <= h < h_R,
//   F_R = F_R0 (a_i a_j / (a_i + a_j)) / a_s  n                 for h < 0 (constant in an overlap),
//   0 beyond h_R = cutoff x lambda.
// a_s the small radius, lambda the Debye length (absolute, in the units of the radii); the
// amplitude's a_i a_j/(a_i + a_j) is Derjaguin's scaling with the reduced radius (F_R0/2 for two
// small spheres). Conservative: U = F_amp lambda (e^(-h/lambda) - e^(-h_R/lambda)) for
// 0 <= h < h_R, U(0) - F_amp h in an overlap.
#pragma once

#include <cmath>

#include "engine/parameters.hpp"
#include "engine/vec3.hpp"

namespace densa::engine {

struct RepulsionModel {
  double force = 0.0;         // F_R0 (0: off)
  double length = 0.02;       // lambda
  double cutoff = 7.0;        // h_R / lambda
  double small_radius = 1.0;  // a_s
  bool on() const { return force > 0.0; }
  double gap_cut() const { return cutoff * length; }  // h_R
};

inline RepulsionModel repulsion_model(const Parameters& p) {
  return {p.repulsion.force, p.repulsion.length, p.repulsion.cutoff, p.system.radius_small};
}

// The gap h_R to which the repulsion reaches, 0 when it is off: what the reach of a pair, the
// pair list's distance and the box-size check add.
inline double repulsion_reach(const RepulsionModel& m) { return m.on() ? m.gap_cut() : 0.0; }

// The amplitude F_R0 a_i a_j / ((a_i + a_j) a_s) of a pair.
inline double repulsion_amplitude(const RepulsionModel& m, double ai, double aj) {
  return m.force * (ai * aj / (ai + aj)) / m.small_radius;
}

// |F_R| at gap h (h < h_R), for a pair of amplitude `amplitude` and Debye length `length`.
inline double repulsion_magnitude(double amplitude, double length, double h) {
  return h > 0.0 ? amplitude * std::exp(-h / length) : amplitude;
}

// Its stiffness max |dF/dh| = F_amp / lambda (at h = 0+; none in an overlap), for the time step.
inline double repulsion_stiffness(const RepulsionModel& m, double amplitude) {
  return amplitude / m.length;
}

// Its potential energy at gap h (0 at and beyond h_R).
inline double repulsion_energy(const RepulsionModel& m, double amplitude, double h) {
  const double h_r = m.gap_cut();
  if (h >= h_r) return 0.0;
  const double tail = std::exp(-h_r / m.length);
  if (h >= 0.0) return amplitude * m.length * (std::exp(-h / m.length) - tail);
  return amplitude * m.length * (1.0 - tail) - amplitude * h;
}

}  // namespace densa::engine
