// The critical load model of friction (docs/model.md, "Forces"; engine/physics/pair_kernels.hpp,
// contact_force): a contact is frictionless, its spring erased, while k_n delta <= F_CL, and
// Coulomb with |F_t| <= mu_p (k_n delta - F_CL) above; the counts z, n_fc and z_nonsliding that
// follow; a run far below the critical load against the frictionless run; and its keys.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "engine/errors.hpp"
#include "engine/force_pass/pair_forces.hpp"
#include "engine/observables/thermo.hpp"
#include "engine/physics/pair_kernels.hpp"
#include "engine/simulation.hpp"
#include "io/config.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Vec3;

// Two unit spheres along x with overlap delta: F_n = k_n delta.
engine::PairGeometry touching(double overlap) {
  return engine::pair_geometry(Vec3{2.0 - overlap, 0, 0}, 1.0, 1.0);
}

constexpr double kKn = 1e4, kKt = 1e4, kMu = 0.5, kFcl = 50.0;

TEST(CriticalLoad, BelowItAContactIsFrictionlessAndItsSpringErased) {
  const engine::ContactModel m{kKn, kKt, kMu, kFcl};
  const auto g = touching(2e-3);  // F_n = 20 < F_CL
  Vec3 xi{0.0, 1e-3, 0.0};        // a spring left from a heavier load
  const auto f = engine::contact_force(m, g, Vec3{0, 1.0, 0.3}, 1e-3, xi);
  EXPECT_TRUE(f.below_critical_load);
  EXPECT_FALSE(f.sliding);
  EXPECT_EQ(norm(f.tangential), 0.0);
  EXPECT_EQ(norm(xi), 0.0);
  EXPECT_NEAR(norm(f.normal), 20.0, 1e-9);  // the normal spring is unchanged
}

TEST(CriticalLoad, AboveItTheCoulombLimitIsMuTimesTheLoadBeyondTheCriticalLoad) {
  const engine::ContactModel m{kKn, kKt, kMu, kFcl};
  const auto g = touching(1e-2);  // F_n = 100: the limit is mu_p (100 - 50) = 25, not 50
  const double fn = engine::normal_force_magnitude(m, g.h);
  Vec3 xi{};
  const Vec3 du{0, 1.0, 0};
  // Sticking: one step of dt = 1e-3 stretches the spring by 1e-3, F_t = 10.
  auto f = engine::contact_force(m, g, du, 1e-3, xi);
  EXPECT_FALSE(f.sliding);
  EXPECT_FALSE(f.below_critical_load);
  EXPECT_NEAR(f.tangential.y, -10.0, 1e-9);
  // The third step would reach 30: it slides on the limit.
  for (int s = 0; s < 2; ++s) f = engine::contact_force(m, g, du, 1e-3, xi);
  EXPECT_TRUE(f.sliding);
  EXPECT_NEAR(norm(f.tangential), kMu * (fn - kFcl), 1e-12 * kMu * fn);
  // With constant friction the same slip is still stuck, at 30 < mu_p F_n = 50.
  const engine::ContactModel constant{kKn, kKt, kMu, 0.0};
  Vec3 xc{};
  engine::ContactForce fc;
  for (int s = 0; s < 3; ++s) fc = engine::contact_force(constant, g, du, 1e-3, xc);
  EXPECT_FALSE(fc.sliding);
  EXPECT_NEAR(fc.tangential.y, -30.0, 1e-9);
}

TEST(CriticalLoad, TheTangentialCapacityGrowsFromZeroAtTheSwitch) {
  const engine::ContactModel m{kKn, kKt, kMu, kFcl};
  for (const double excess : {1e-6, 1e-3, 1.0}) {
    const auto g = touching((kFcl + excess) / kKn);
    const double fn = engine::normal_force_magnitude(m, g.h);
    ASSERT_GT(fn, kFcl);
    Vec3 xi{};
    engine::ContactForce f;
    for (int s = 0; s < 20; ++s) f = engine::contact_force(m, g, Vec3{0, 0, 1.0}, 1e-3, xi);
    EXPECT_TRUE(f.sliding) << excess;
    EXPECT_NEAR(norm(f.tangential), kMu * (fn - kFcl), 1e-9 * kFcl) << excess;
  }
}

TEST(CriticalLoad, UnloadingBelowItErasesTheSpringAndReloadingStartsAFreshOne) {
  const engine::ContactModel m{kKn, kKt, kMu, kFcl};
  const Vec3 du{0, 1.0, 0};
  Vec3 xi{};
  engine::contact_force(m, touching(1e-2), du, 1e-3, xi);
  engine::contact_force(m, touching(1e-2), du, 1e-3, xi);
  EXPECT_NEAR(xi.y, 2e-3, 1e-15);
  const auto below = engine::contact_force(m, touching(4e-3), du, 1e-3, xi);  // F_n = 40
  EXPECT_TRUE(below.below_critical_load);
  EXPECT_EQ(norm(xi), 0.0);
  const auto again = engine::contact_force(m, touching(1e-2), du, 1e-3, xi);
  EXPECT_NEAR(again.tangential.y, -kKt * 1e-3, 1e-9);  // one step's stretch, not three
}

// The friction only takes energy out: on a sliding contact above F_CL the tangential force on i
// opposes the slip of i's surface against j's, F_t . du_t < 0 (docs/model.md, "Forces").
TEST(CriticalLoad, SlidingAboveItDissipates) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const engine::ContactModel m{kKn, kKt, kMu, kFcl};
  for (int k = 0; k < 100; ++k) {
    Vec3 n{u(rng), u(rng), u(rng)};
    n = (1.0 / norm(n)) * n;
    const auto g = engine::pair_geometry((2.4 - 0.01 * (1.5 + u(rng))) * n, 1.0, 1.4);
    const Vec3 du{u(rng), u(rng), u(rng)};
    const Vec3 ut = du - dot(du, g.n) * g.n;
    Vec3 xi{};
    engine::ContactForce f;
    for (int s = 0; s < 100; ++s) f = engine::contact_force(m, g, du, 0.1, xi);
    ASSERT_TRUE(f.sliding) << k;
    EXPECT_LT(dot(f.tangential, ut), 0.0) << k;
  }
}

// Five unit spheres: pairs (0, 1) and (2, 3) touching along x, sphere 4 alone; the first pair
// lightly loaded (delta = 0.002, F_n = 20), the second heavily (0.01, 100). In each the first
// sphere moves along y: one step of dt = 1e-3 stretches the springs to k_t dt |du_t| = 40, beyond
// the heavy contact's limit mu_p (F_n - F_CL) = 25 and within its constant-friction one, 50.
std::unique_ptr<engine::Simulation> a_light_and_a_heavy_contact(const std::string& model,
                                                                double critical_load) {
  engine::Parameters p;
  p.shear.rate = 0.0;
  p.lubrication.enabled = false;
  p.contact.friction = kMu;
  p.contact.friction_model = model;
  p.contact.critical_load = critical_load;
  p.run.dt = 1e-3;
  const double L = 30.0;
  std::vector<testing_support::Sphere> s(5);
  s[0].position = {5.0, 5.0, 5.0};
  s[1].position = {5.0 + 2.0 - 0.002, 5.0, 5.0};
  s[2].position = {5.0, 15.0, 15.0};
  s[3].position = {5.0 + 2.0 - 0.01, 15.0, 15.0};
  s[4].position = {20.0, 25.0, 25.0};
  s[0].velocity = {0.0, 4.0, 0.0};
  s[2].velocity = {0.0, 4.0, 0.0};
  auto sim = testing_support::make_sim(p, s, L);
  sim->step();
  return sim;
}

TEST(CriticalLoad, OnlyContactsAboveItCountAsFrictional) {
  const auto sim = a_light_and_a_heavy_contact("critical_load", kFcl);
  const auto th = engine::compute_thermo(*sim);
  EXPECT_DOUBLE_EQ(th.z, 2.0 * 2 / 5);     // both contacts
  EXPECT_DOUBLE_EQ(th.n_fc, 2.0 * 1 / 5);  // the heavy one
  EXPECT_EQ(th.z_nonsliding, 0.0);         // and it slides
  EXPECT_DOUBLE_EQ(th.sliding_fraction, 0.5);
  const auto& pf = sim->forces().pair_forces();
  int light = 0, heavy = 0;
  for (std::size_t k = 0; k < sim->pairs().size(); ++k) {
    if (!(pf.state[k] & engine::kPairContact)) continue;
    const auto c = sim->forces().contact_forces(sim->particles(), sim->pairs(), sim->box(), k);
    if (pf.state[k] & engine::kPairBelowCriticalLoad) {
      ++light;
      EXPECT_LT(norm(c.normal), kFcl);
      EXPECT_EQ(norm(c.tangential), 0.0);
    } else {
      ++heavy;
      EXPECT_TRUE(pf.state[k] & engine::kPairSliding);
      EXPECT_NEAR(norm(c.tangential), kMu * (norm(c.normal) - kFcl), 1e-9);
    }
  }
  EXPECT_EQ(light, 1);
  EXPECT_EQ(heavy, 1);
  // With constant friction both are frictional, and the heavy one sticks (40 < mu_p F_n = 50).
  const auto th_constant = engine::compute_thermo(*a_light_and_a_heavy_contact("constant", 0.0));
  EXPECT_DOUBLE_EQ(th_constant.n_fc, 2.0 * 2 / 5);
  EXPECT_DOUBLE_EQ(th_constant.z_nonsliding, 2.0 * 1 / 5);
}

// Far below the critical load no contact ever has friction: a dense sheared run is the
// frictionless run, to the bit, with n_fc = 0 < z; just above zero it is the constant-friction
// run's, n_fc = z.
engine::Parameters dense_sheared(double friction, const std::string& model, double load) {
  engine::Parameters p;
  p.system.n = 200;
  p.system.phi = 0.56;
  p.shear.rate = 1e-3;
  p.contact.friction = friction;
  p.contact.friction_model = model;
  p.contact.critical_load = load;
  return p;
}

TEST(CriticalLoad, FarBelowItARunIsTheFrictionlessRunAndNcfIsZero) {
  engine::Simulation clm(dense_sheared(1.0, "critical_load", 1e9));
  engine::Simulation frictionless(dense_sheared(0.0, "constant", 0.0));
  for (auto* s : {&clm, &frictionless}) {
    s->set_pair_detail(true);
    s->run_steps(2000);
  }
  const auto& a = clm.particles().position;
  const auto& b = frictionless.particles().position;
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])), 0);
  const auto th = engine::compute_thermo(clm);
  const auto th0 = engine::compute_thermo(frictionless);
  EXPECT_GT(th.z, 0.5);
  EXPECT_EQ(th.z, th0.z);
  EXPECT_EQ(th.n_fc, 0.0);
  EXPECT_EQ(th.eta_r, th0.eta_r);
}

TEST(CriticalLoad, JustAboveZeroEveryContactIsFrictional) {
  engine::Simulation clm(dense_sheared(1.0, "critical_load", 1e-12));
  clm.set_pair_detail(true);
  clm.run_steps(2000);
  const auto th = engine::compute_thermo(clm);
  EXPECT_GT(th.z, 0.5);
  EXPECT_EQ(th.n_fc, th.z);
}

TEST(CriticalLoad, KeysDefaultToConstantFrictionAndBadValuesNameTheKey) {
  const engine::Parameters d = io::parse_config("", "t", {});
  EXPECT_EQ(d.contact.friction_model, "constant");
  EXPECT_EQ(d.contact.critical_load, 0.0);
  const engine::Parameters q = io::parse_config(
      "", "t", {"contact.friction_model=\"critical_load\"", "contact.critical_load=2.5"});
  EXPECT_EQ(q.contact.friction_model, "critical_load");
  EXPECT_EQ(q.contact.critical_load, 2.5);
  EXPECT_NO_THROW(engine::Simulation::validate(q));
  const std::vector<std::pair<std::vector<std::string>, std::string>> bad = {
      {{"contact.friction_model=\"threshold\""}, "contact.friction_model"},
      {{"contact.friction_model=\"critical_load\""}, "contact.critical_load"},
      {{"contact.friction_model=\"critical_load\"", "contact.critical_load=-1"},
       "contact.critical_load"},
      {{"contact.critical_load=3"}, "contact.critical_load"},
  };
  for (const auto& [sets, key] : bad) {
    const engine::Parameters b = io::parse_config("", "t", sets);
    try {
      engine::Simulation::validate(b);
      ADD_FAILURE() << sets.back() << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace densa
