// The default time step and the stability limit, from the parameters (docs/model.md, "Dynamics").
//
// Time scales (m_eff = m_s/2, the reduced mass of two small spheres):
//   contact      t_c   = pi sqrt(m_eff / k_n)                (half-period of a Hookean collision)
//   lubrication  t_lub = min over size pairs of m_red / X_A(h_min a')  (squeeze relaxation)
//   drag         t_d   = m_s / (6 pi eta a_s)
//   repulsion    t_R   = min over size pairs of pi sqrt(m_red / k_R), k_R = F_amp / lambda its
//                        stiffness at contact (engine/physics/repulsion.hpp; only when it is on)
// Default  dt = 0.45 min(t_c/10, t_lub, t_d, t_R/10)  — for the paper's parameters t_lub = 4.44e-3
// and dt = 2.0e-3, the value measured stable at phi <= 0.56 (the stiffest collective lubrication
// mode times dt is then ~1.1 against the velocity-Verlet limit of 2).
// Limit    dt_max = min(t_c/5, 0.8 t_lub, t_d, t_R/5): an isolated squeeze mode is stable for
// dt < 2 t_lub, and collective modes in a dense packing are up to ~2.5x stiffer; t_c/5 keeps
// >= 5 steps per collision.
#pragma once

#include "engine/parameters.hpp"

namespace densa::engine {

struct TimeScales {
  double contact = 0.0;
  double lubrication = 0.0;  // infinite (1e300) when lubrication is off
  double drag = 0.0;
  double repulsion = 1e300;  // infinite (1e300) when the repulsion is off
};

TimeScales time_scales(const Parameters& p);
double default_time_step(const Parameters& p);
double stable_time_step_limit(const Parameters& p);

}  // namespace densa::engine
