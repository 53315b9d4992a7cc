// Suspension temperature (docs/model.md, "Stress and observables"): Theta_s = eta_f du / (a P).
// The box is cut into n_b^3 blocks; du is the RMS deviation of the particles' non-affine
// velocities u_i - rate y_i x from their block's mean non-affine velocity; Theta_s averages du
// over blocks holding >= 2 particles (a = a_s; P the box pressure). Undefined (NaN) when P <= 0 or
// when no block holds two particles.
#pragma once

#include <limits>
#include <vector>

#include "engine/state/lees_edwards_box.hpp"
#include "engine/vec3.hpp"

namespace densa::engine {

// Block-averaged RMS velocity fluctuation du for non-affine velocities `v` at `position`; NaN
// when no block holds two particles.
double block_velocity_fluctuation(const std::vector<Vec3>& position, const std::vector<Vec3>& v,
                                  double box_length, int blocks_per_side);

inline double suspension_temperature(double viscosity, double du, double a, double pressure) {
  return pressure > 0.0 ? viscosity * du / (a * pressure)
                        : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace densa::engine
