// A shear rate that changes between batches of steps (Simulation::set_shear_rate): the strain
// goes on from where it was, the Lees-Edwards images follow it, and the affine flow, the drag and
// the rate-based observables take the new rate (docs/model.md, "Dynamics").
#include <gtest/gtest.h>

#include <cmath>

#include "engine/observables/thermo.hpp"
#include "engine/simulation.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Vec3;

// Eight small spheres far apart in a box of side 40 (phi ~ 5e-4): no pair within reach, so each
// sphere relaxes to the local flow U = rate y x on the drag time m/(6 pi eta_f a) = 2.2.
std::unique_ptr<engine::Simulation> dilute(double rate) {
  engine::Parameters p;
  p.shear.rate = rate;
  p.lubrication.enabled = false;
  p.run.dt = 1e-2;
  const double L = 40.0;
  std::vector<testing_support::Sphere> s;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) {
        testing_support::Sphere q;
        q.position = {5.0 + 20.0 * a, 5.0 + 20.0 * b + 3.0 * c, 5.0 + 20.0 * c};
        q.velocity = {rate * q.position.y, 0.0, 0.0};
        q.omega = {0.0, 0.0, -0.5 * rate};
        s.push_back(q);
      }
  return testing_support::make_sim(p, s, L);
}

TEST(VaryingRate, TheStrainGoesOnFromWhereItWasAndTheImagesFollowIt) {
  auto sim = dilute(1e-2);
  sim->run_steps(300);  // t = 3
  EXPECT_NEAR(sim->strain(), 3e-2, 1e-15);
  sim->set_shear_rate(3e-2);
  EXPECT_EQ(sim->shear_rate(), 3e-2);
  EXPECT_NEAR(sim->strain(), 3e-2, 1e-15);  // no jump at the change
  sim->run_steps(200);                      // t = 5
  const double expected = 1e-2 * 3.0 + 3e-2 * 2.0;
  EXPECT_NEAR(sim->strain(), expected, 1e-14);
  EXPECT_EQ(sim->box().shear_rate(), 3e-2);
  const double L = sim->box().length();
  EXPECT_NEAR(sim->box().offset(), std::fmod(expected * L, L), 1e-12);
  sim->set_shear_rate(0.0);  // stopped: the strain stays
  sim->run_steps(100);
  EXPECT_NEAR(sim->strain(), expected, 1e-14);
}

TEST(VaryingRate, TheSpheresRelaxToTheNewFlowAndTheStressFollows) {
  auto sim = dilute(1e-2);
  sim->run_steps(3000);  // 13 drag times at the first rate
  const auto before = engine::compute_thermo(*sim);
  sim->set_shear_rate(2e-2);
  sim->run_steps(3000);
  const auto after = engine::compute_thermo(*sim);
  for (const auto& [r, u] : [&] {
         std::vector<std::pair<Vec3, Vec3>> ru;
         for (std::size_t i = 0; i < sim->particles().size(); ++i)
           ru.emplace_back(sim->particles().position[i], sim->particles().velocity[i]);
         return ru;
       }()) {
    EXPECT_NEAR(u.x, 2e-2 * r.y, 1e-6 * 2e-2 * 40.0) << r.y;
    EXPECT_NEAR(u.y, 0.0, 1e-9);
  }
  // The dilute suspension is Newtonian: the same eta_r at both rates, twice the stress.
  EXPECT_NEAR(after.eta_r, before.eta_r, 1e-6 * before.eta_r);
  EXPECT_NEAR(after.sigma_xy, 2.0 * before.sigma_xy, 1e-6 * after.sigma_xy);
  EXPECT_GT(before.eta_r, 1.0);
}

}  // namespace
}  // namespace densa
