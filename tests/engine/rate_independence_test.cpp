// Rate independence (docs/model.md "Rate independence"): in the overdamped, hard-sphere regime
// the stresses scale with eta_f rate, so eta_r and eta_r_contact as functions of the strain do
// not depend on the shear rate, nor on the time step. The full check, to steady state, is
// examples/rate_independence.sh; this is its small, fast form.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "engine/observables/steady_average.hpp"
#include "engine/observables/thermo.hpp"
#include "engine/simulation.hpp"
#include "engine/state/time_step.hpp"

namespace densa {
namespace {

// N = 300 at phi = 0.50, mu_p = 1, eta_f = 1, h_min = 1e-2 a' and rate 1e-2: the Stokes number
// rho rate a^2 / eta_f = 0.01 and rate t_c = 4.5e-4 (hard), as for the paper's parameters
// (eta_f = 0.1, rate 1e-3), at a tenth of their steps per unit strain (the default dt is
// 2e-3 for both).
engine::Parameters system_at(double rate, double dt) {
  engine::Parameters p;
  p.system.n = 300;
  p.system.phi = 0.50;
  p.system.seed = 3;
  p.fluid.viscosity = 1.0;
  p.lubrication.h_min = 1e-2;
  p.shear.rate = rate;
  p.run.dt = dt;
  return p;
}

struct Estimate {
  double mean = 0.0, err = 0.0;
};
struct Window {
  Estimate eta_r, eta_r_contact;
};

// The mean over the window and its standard error (Flyvbjerg-Petersen blocking down to 4
// blocks, docs/model.md "Steady-state statistics"; with 40 samples of a correlated series,
// a lower bound).
Estimate estimate(const std::vector<double>& window) {
  const engine::SteadyAverage a = engine::steady_average(window, 4);
  return {a.mean.value_or(NAN), a.error.err.value_or(NAN)};
}

// From the packing of the seed to strain 0.3, a thermo sample every 0.005 of strain; the
// estimates over (0.1, 0.3], past the first loading.
Window sheared(double rate, double dt) {
  engine::Simulation sim(system_at(rate, dt));
  const auto every = static_cast<std::int64_t>(std::llround(0.005 / (rate * dt)));
  std::vector<double> eta_r, eta_r_contact;
  for (int sample = 1; sample <= 60; ++sample) {
    sim.run_steps(every, true);
    if (sample <= 20) continue;
    const engine::ThermoSample t = engine::compute_thermo(sim);
    eta_r.push_back(t.eta_r);
    eta_r_contact.push_back(t.eta_r_contact);
  }
  return {estimate(eta_r), estimate(eta_r_contact)};
}

// Each run starts from the same packing: over this short a strain the rate-independent dynamics
// take them along the same path in strain (the chaos of the flow has not yet separated them),
// so they agree much better than their statistical errors, which they must at any strain.
// What is left: O(St) between the two rates (St = 0.01 against 0.005), O(rate dt) between
// the two steps. Measured (this test's output, `build/tests/densa_tests
// --gtest_filter='RateIndependence.*'`): eta_r over the window 37.15 +- 1.70 (its statistical
// error); the half rate +0.32 %, the half step +0.0022 %; eta_r_contact 28.84 +- 1.87, +0.42 %
// and +0.0032 %. Out of the regime, at 20 times the density (St = 0.2 against 0.1), the half
// rate gives -3.1 % and -3.8 % (and the half step +0.20 %); with steps 1.7 times longer, the
// half step +0.0043 %.
TEST(RateIndependence, EtaRDependsNeitherOnTheShearRateNorOnTheTimeStep) {
  omp_set_num_threads(1);
  const double rate = 1e-2;
  const double dt = engine::default_time_step(system_at(rate, 0.0));
  ASSERT_NEAR(dt, 2e-3, 1e-4);
  const Window base = sheared(rate, dt);
  const Window half_rate = sheared(0.5 * rate, dt);
  const Window half_step = sheared(rate, 0.5 * dt);
  auto report = [&](const char* what, const Estimate& a, const Estimate& r, const Estimate& s) {
    std::cout << what << " over the window: " << a.mean << " +- " << a.err << "; half rate "
              << 100 * (r.mean / a.mean - 1) << " %, half step " << 100 * (s.mean / a.mean - 1)
              << " %\n";
  };
  report("eta_r", base.eta_r, half_rate.eta_r, half_step.eta_r);
  report("eta_r_contact", base.eta_r_contact, half_rate.eta_r_contact, half_step.eta_r_contact);
  for (const auto& [a, b] : {std::pair{base.eta_r, half_rate.eta_r},
                             {base.eta_r, half_step.eta_r},
                             {base.eta_r_contact, half_rate.eta_r_contact},
                             {base.eta_r_contact, half_step.eta_r_contact}}) {
    ASSERT_GT(a.err, 0.0);
    EXPECT_LT(std::abs(a.mean - b.mean), std::hypot(a.err, b.err));  // within the errors
  }
  EXPECT_GT(base.eta_r_contact.mean, 0.5 * base.eta_r.mean);  // the contacts carry the stress
  EXPECT_NEAR(half_rate.eta_r.mean / base.eta_r.mean, 1.0, 0.01);
  EXPECT_NEAR(half_rate.eta_r_contact.mean / base.eta_r_contact.mean, 1.0, 0.01);
  EXPECT_NEAR(half_step.eta_r.mean / base.eta_r.mean, 1.0, 5e-4);
  EXPECT_NEAR(half_step.eta_r_contact.mean / base.eta_r_contact.mean, 1.0, 5e-4);
}

}  // namespace
}  // namespace densa
