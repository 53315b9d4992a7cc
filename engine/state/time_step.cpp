#include "engine/state/time_step.hpp"

#include <algorithm>
#include <cmath>

#include "engine/physics/drag.hpp"
#include "engine/physics/pair_kernels.hpp"
#include "engine/physics/repulsion.hpp"
#include "engine/state/particle_store.hpp"

namespace densa::engine {

TimeScales time_scales(const Parameters& p) {
  TimeScales t;
  const double as = std::min(p.system.radius_small, p.system.radius_large);
  const double ms = sphere_mass(p.system.density, as);
  t.contact = M_PI * std::sqrt(0.5 * ms / p.contact.kn);
  t.drag = ms / stokes_drag_coefficient(p.fluid.viscosity, as);
  t.lubrication = 1e300;
  if (p.lubrication.enabled) {
    const LubricationModel lubrication{p.fluid.viscosity, p.lubrication.h_cut, p.lubrication.h_min};
    const double radii[2] = {p.system.radius_small, p.system.radius_large};
    for (double ai : radii)
      for (double aj : radii) {
        const double mi = sphere_mass(p.system.density, ai), mj = sphere_mass(p.system.density, aj);
        const double m_red = mi * mj / (mi + mj);
        // X_A at the floor h_min a', the stiffest squeeze resistance
        const double xa = pair_constants(ai, aj, lubrication).squeeze_at_floor;
        t.lubrication = std::min(t.lubrication, m_red / xa);
      }
  }
  const RepulsionModel repulsion = repulsion_model(p);
  if (repulsion.on()) {
    const double radii[2] = {p.system.radius_small, p.system.radius_large};
    for (double ai : radii)
      for (double aj : radii) {
        const double mi = sphere_mass(p.system.density, ai), mj = sphere_mass(p.system.density, aj);
        const double k = repulsion_stiffness(repulsion, repulsion_amplitude(repulsion, ai, aj));
        t.repulsion = std::min(t.repulsion, M_PI * std::sqrt(mi * mj / (mi + mj) / k));
      }
  }
  return t;
}

double default_time_step(const Parameters& p) {
  const TimeScales t = time_scales(p);
  return 0.45 * std::min({t.contact / 10.0, t.lubrication, t.drag, t.repulsion / 10.0});
}

double stable_time_step_limit(const Parameters& p) {
  const TimeScales t = time_scales(p);
  return std::min({t.contact / 5.0, 0.8 * t.lubrication, t.drag, t.repulsion / 5.0});
}

}  // namespace densa::engine
