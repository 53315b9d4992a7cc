// The strain-0 row of thermo.csv is the packing as built, before it has flowed (docs/model.md
// "The strain-0 row"): its normal contact forces are those of the packing's residual overlaps,
// the same at every shear rate, so their part of eta_r^c = sigma^c_xy / (eta_f rate) scales as
// 1/rate; its lubrication stress is that of the imposed affine velocities, proportional to the
// rate, so eta_r^h there does not depend on it. (With friction, the tangential springs also hold
// one step of affine sliding, a part proportional to the rate.)
#include <gtest/gtest.h>

#include "engine/observables/thermo.hpp"

namespace densa {
namespace {

engine::ThermoSample first_row(double rate) {
  engine::Parameters p;
  p.contact.friction = 0.0;  // normal contact forces only
  p.system.n = 200;
  p.system.phi = 0.5;
  p.shear.rate = rate;
  const engine::Simulation sim(p);
  return engine::compute_thermo(sim);
}

TEST(ThermoFirstRow, ContactStressOfTheStrainZeroRowIsTheStaticStressOfThePacking) {
  const auto fast = first_row(1e-3), slow = first_row(1e-5);
  EXPECT_GT(fast.max_overlap, 0.0);  // residual overlaps of the packing (< 1e-3 a')
  EXPECT_LT(fast.max_overlap, 1e-3);
  const double sigma_c_fast = fast.eta_r_contact * 0.1 * 1e-3;  // eta_f = 0.1
  const double sigma_c_slow = slow.eta_r_contact * 0.1 * 1e-5;
  EXPECT_NE(sigma_c_fast, 0.0);
  EXPECT_NEAR(sigma_c_slow, sigma_c_fast, 1e-9 * std::abs(sigma_c_fast));
  EXPECT_NEAR(slow.eta_r_contact, 100.0 * fast.eta_r_contact,
              1e-9 * std::abs(100.0 * fast.eta_r_contact));
  EXPECT_NEAR(slow.eta_r_hydro, fast.eta_r_hydro, 1e-9 * std::abs(fast.eta_r_hydro));
}

}  // namespace
}  // namespace densa
