#include "engine/observables/thermo.hpp"

#include <cmath>
#include <limits>

#include "engine/force_pass/pair_forces.hpp"
#include "engine/observables/stress.hpp"
#include "engine/observables/suspension_temperature.hpp"

namespace densa::engine {

namespace {
struct Column {
  const char* name;
  double ThermoSample::*field;
};
const Column kColumns[] = {
    {"strain", &ThermoSample::strain},
    {"time", &ThermoSample::time},
    {"eta_r", &ThermoSample::eta_r},
    {"eta_r_contact", &ThermoSample::eta_r_contact},
    {"eta_r_hydro", &ThermoSample::eta_r_hydro},
    {"eta_r_repulsion", &ThermoSample::eta_r_repulsion},
    {"sigma_xy", &ThermoSample::sigma_xy},
    {"pressure", &ThermoSample::pressure},
    {"mu", &ThermoSample::mu},
    {"J", &ThermoSample::J},
    {"N1", &ThermoSample::N1},
    {"N2", &ThermoSample::N2},
    {"z", &ThermoSample::z},
    {"n_fc", &ThermoSample::n_fc},
    {"z_nonsliding", &ThermoSample::z_nonsliding},
    {"sliding_fraction", &ThermoSample::sliding_fraction},
    {"theta_s", &ThermoSample::theta_s},
    {"max_overlap", &ThermoSample::max_overlap},
    {"sigma_active_xy", &ThermoSample::sigma_active_xy},
    {"pressure_active", &ThermoSample::pressure_active},
    {"nonaffine_momentum", &ThermoSample::nonaffine_momentum},
};
}  // namespace

const std::vector<std::string>& thermo_columns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& c : kColumns) v.emplace_back(c.name);
    return v;
  }();
  return names;
}

double thermo_value(const ThermoSample& s, std::size_t column) {
  return s.*(kColumns[column].field);
}

double& thermo_field(ThermoSample& s, std::size_t column) { return s.*(kColumns[column].field); }

std::vector<Vec3> nonaffine_velocities(const Simulation& sim) {
  const auto& p = sim.particles();
  std::vector<Vec3> v(p.size());
  const double rate = sim.shear_rate();
  for (std::size_t i = 0; i < p.size(); ++i)
    v[i] = nonaffine_velocity(p.velocity[i], p.position[i], rate);
  return v;
}

ThermoSample compute_thermo(const Simulation& sim) {
  constexpr double undefined = std::numeric_limits<double>::quiet_NaN();
  const Parameters& prm = sim.params();
  ThermoSample s;
  s.step = sim.step_count();
  s.strain = sim.strain();
  s.time = sim.time();
  const StressParts st = compute_stress(sim);
  const double eta = prm.fluid.viscosity, rate = sim.shear_rate();
  const double scale = rate > 0.0 ? 1.0 / (eta * rate) : undefined;
  s.eta_r_contact = st.contact(0, 1) * scale;
  s.eta_r_hydro = (st.hydro(0, 1) + st.drag(0, 1)) * scale;
  s.eta_r = 1.0 + s.eta_r_contact + s.eta_r_hydro;
  s.sigma_xy = eta * rate + st.contact(0, 1) + st.hydro(0, 1) + st.drag(0, 1);
  Tensor3 particle = st.contact + st.hydro;
  // The repulsion's part (only when it is on: adding its zeros would turn a -0 into +0).
  s.eta_r_repulsion = st.repulsion(0, 1) * scale;
  if (sim.forces().repulsion_model().on()) {
    s.eta_r += s.eta_r_repulsion;
    s.sigma_xy += st.repulsion(0, 1);
    particle += st.repulsion;
  }
  s.pressure = pressure_of(particle);
  s.N1 = particle(0, 0) - particle(1, 1);
  s.N2 = particle(1, 1) - particle(2, 2);
  s.mu = s.pressure > 0.0 ? s.sigma_xy / s.pressure : undefined;
  s.J = s.pressure > 0.0 ? eta * rate / s.pressure : undefined;
  s.sigma_active_xy = st.active(0, 1);
  s.pressure_active = pressure_of(st.active);

  const auto& pf = sim.forces().pair_forces();
  std::size_t contacts = 0, sliding = 0, frictionless = 0;
  for (std::uint8_t state : pf.state) {
    if (state & kPairContact) {
      ++contacts;
      if (state & kPairSliding) ++sliding;
      if (state & kPairBelowCriticalLoad) ++frictionless;
    }
  }
  const double n = static_cast<double>(sim.particles().size());
  s.z = 2.0 * static_cast<double>(contacts) / n;
  // Frictional contacts: all of them with constant friction (mu_p > 0), those above F_CL with the
  // critical load model.
  const std::size_t frictional = prm.contact.friction > 0.0 ? contacts - frictionless : 0;
  s.n_fc = 2.0 * static_cast<double>(frictional) / n;
  // The constraint-counting convention of dry granular matter: only the frictional contacts under
  // the Coulomb limit hold a tangential constraint (docs/model.md, "Stress and observables").
  // (a sliding contact is a frictional one: only those reach the Coulomb limit)
  s.z_nonsliding = 2.0 * static_cast<double>(frictional - sliding) / n;
  s.sliding_fraction =
      contacts > 0 ? static_cast<double>(sliding) / static_cast<double>(contacts) : undefined;
  s.max_overlap = sim.last_force_stats().max_overlap;

  const auto v = nonaffine_velocities(sim);
  const auto& p = sim.particles();
  const double du = block_velocity_fluctuation(p.position, v, sim.box().length(),
                                               static_cast<int>(prm.analysis.theta_blocks));
  s.theta_s = suspension_temperature(
      eta, du, std::min(prm.system.radius_small, prm.system.radius_large), s.pressure);
  Vec3 mom{};
  double mass = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    mom += p.mass[i] * v[i];
    mass += p.mass[i];
  }
  s.nonaffine_momentum = norm(mom) / mass;
  return s;
}

}  // namespace densa::engine
