// One row of thermo output: the rheology and microstructure of docs/model.md ("Stress and
// observables") for the current state.
//   eta_r = 1 + (sigma^c + sigma^h + sigma^d + sigma^R)_xy / (eta_f rate), eta_r_contact =
//   sigma^c_xy/(eta_f rate), eta_r_hydro = (sigma^h + sigma^d)_xy/(eta_f rate) (lubrication +
//   drag), eta_r_repulsion = sigma^R_xy/(eta_f rate) (0 with the repulsion off);
//   sigma_xy = eta_f rate eta_r (total shear stress); P = -tr(sigma^c + sigma^h + sigma^R)/3;
//   N1 = s_xx - s_yy, N2 = s_yy - s_zz of sigma^c + sigma^h + sigma^R; mu = sigma_xy / P;
//   J = eta_f rate/P;
//   z = 2 N_contacts / N; n_fc = 2 N_frictional / N (frictional contacts per particle: all if
//   mu_p > 0, none if 0, those above F_CL with the critical load model);
//   z_nonsliding = 2 N_nonsliding / N (frictional contacts under the Coulomb limit);
//   sliding = fraction of contacts at the Coulomb limit; theta_s (engine/suspension_temperature).
// A ratio without a denominator is undefined, NaN (docs/model.md "Undefined values"): the
// viscosities when rate = 0, mu, J and theta_s when P <= 0, the sliding fraction without
// contacts. J = 0 at rate = 0 (P > 0) is a value.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/simulation.hpp"

namespace densa::engine {

struct ThermoSample {
  std::int64_t step = 0;  // the step count (written before the columns below)
  double strain = 0, time = 0;
  double eta_r = 0, eta_r_contact = 0, eta_r_hydro = 0, eta_r_repulsion = 0;
  double sigma_xy = 0, pressure = 0, mu = 0, J = 0, N1 = 0, N2 = 0;
  double z = 0, n_fc = 0, z_nonsliding = 0, sliding_fraction = 0, theta_s = 0, max_overlap = 0;
  double sigma_active_xy = 0, pressure_active = 0;
  double nonaffine_momentum = 0;  // |sum m_i (u_i - rate y_i x)| / sum m_i
};

// Column names in CSV order, and the value of column k.
const std::vector<std::string>& thermo_columns();
double thermo_value(const ThermoSample& s, std::size_t column);
double& thermo_field(ThermoSample& s, std::size_t column);

ThermoSample compute_thermo(const Simulation& sim);

// Non-affine velocities u_i - rate y_i x of every particle.
std::vector<Vec3> nonaffine_velocities(const Simulation& sim);

}  // namespace densa::engine
