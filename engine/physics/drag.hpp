// Stokes drag on a sphere of radius a in a fluid of viscosity eta (docs/model.md, "Forces"):
//   F = 6 pi eta a (U(r) - u),  T = 8 pi eta a^3 (Omega - w).
// Its coefficients, written once: the particle pass applies them, the time step takes the drag
// relaxation m/(6 pi eta a) from them, Simulation::validate the active terminal speed
// F_a/(6 pi eta a).
#pragma once

#include <cmath>

namespace densa::engine {

// 6 pi eta a
inline double stokes_drag_coefficient(double viscosity, double radius) {
  return 6.0 * M_PI * viscosity * radius;
}

// 8 pi eta a^3
inline double rotational_drag_coefficient(double viscosity, double radius) {
  return 8.0 * M_PI * viscosity * radius * radius * radius;
}

}  // namespace densa::engine
