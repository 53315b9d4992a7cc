// The double-layer repulsion (docs/model.md, "Forces"; engine/physics/repulsion.hpp) on two
// spheres of radii 1 and 1.4: its force against the formula at every gap of its range, with and
// without lubrication (the pair pass's two loops), its stress, its conservation of energy, a
// pair that comes into its range from the list's skin, its time step and its keys.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/errors.hpp"
#include "engine/force_pass/pair_forces.hpp"
#include "engine/observables/stress.hpp"
#include "engine/observables/thermo.hpp"
#include "engine/physics/repulsion.hpp"
#include "engine/state/time_step.hpp"
#include "io/config.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Vec3;

constexpr double kAi = 1.0, kAj = 1.4, kL = 30.0, kV = kL * kL * kL;
constexpr double kF0 = 10.0, kLambda = 0.02;  // h_R = 7 lambda = 0.14
const Vec3 kN{0.6, 0.8, 0.0};                 // from j to i

engine::Parameters repulsive(bool lubrication) {
  engine::Parameters p;
  p.shear.rate = 0.0;
  p.lubrication.enabled = lubrication;
  p.repulsion.force = kF0;
  p.repulsion.length = kLambda;
  return p;
}

// Sphere 0 (radius kAi) at r_j + d n, sphere 1 (kAj) at r_j, both at rest.
std::vector<testing_support::Sphere> pair_at_gap(double h, const Vec3& v0 = Vec3{}) {
  std::vector<testing_support::Sphere> s(2);
  const Vec3 rj{15.0, 15.0, 15.0};
  s[0].position = rj + (kAi + kAj + h) * kN;
  s[0].radius = kAi;
  s[0].velocity = v0;
  s[1].position = rj;
  s[1].radius = kAj;
  return s;
}

// F_R0 a_i a_j / ((a_i + a_j) a_s), a_s = 1: the formula, written out.
double amplitude() { return kF0 * kAi * kAj / (kAi + kAj); }

std::size_t index_of_radius(const engine::Simulation& sim, double a) {
  return sim.particles().radius[0] == a ? 0 : 1;
}

TEST(Repulsion, TwoSpheresAtRestFeelTheFormulaAtEveryGapOfItsRange) {
  for (bool lubrication : {true, false})
    for (double h : {1e-4, 0.005, 0.02, 0.06, 0.1, 0.139}) {
      SCOPED_TRACE(::testing::Message() << "lubrication " << lubrication << ", h " << h);
      auto sim = testing_support::make_sim(repulsive(lubrication), pair_at_gap(h), kL);
      ASSERT_EQ(sim->pairs().size(), 1u);
      const std::size_t i = index_of_radius(*sim, kAi), j = 1 - i;
      const double want = amplitude() * std::exp(-h / kLambda);
      for (int c = 0; c < 3; ++c) {
        const double n_c = c == 0 ? kN.x : c == 1 ? kN.y : kN.z;
        const double fi = c == 0   ? sim->particles().force[i].x
                          : c == 1 ? sim->particles().force[i].y
                                   : sim->particles().force[i].z;
        const double fj = c == 0   ? sim->particles().force[j].x
                          : c == 1 ? sim->particles().force[j].y
                                   : sim->particles().force[j].z;
        EXPECT_NEAR(fi, want * n_c, 1e-13 * want);
        EXPECT_EQ(fj, -fi);
      }
      EXPECT_EQ(norm(sim->particles().torque[i]), 0.0);
      EXPECT_EQ(norm(sim->particles().torque[j]), 0.0);
      EXPECT_TRUE(sim->forces().pair_forces().state[0] & engine::kPairRepulsion);
    }
}

TEST(Repulsion, NothingActsBeyondItsRange) {
  for (bool lubrication : {true, false})
    for (double h : {0.1401, 0.3}) {
      auto sim = testing_support::make_sim(repulsive(lubrication), pair_at_gap(h), kL);
      EXPECT_EQ(norm(sim->particles().force[0]), 0.0) << lubrication << " " << h;
      if (sim->pairs().size() == 1) {
        EXPECT_FALSE(sim->forces().pair_forces().state[0] & engine::kPairRepulsion);
      }
    }
}

TEST(Repulsion, InAnOverlapItStaysAtItsContactValueBesideTheSpring) {
  const double h = -0.004;
  auto sim = testing_support::make_sim(repulsive(false), pair_at_gap(h), kL);
  const std::size_t i = index_of_radius(*sim, kAi);
  const double want = amplitude() + engine::ContactParams{}.kn * (-h);
  EXPECT_NEAR(dot(sim->particles().force[i], kN), want, 1e-12 * want);
  EXPECT_NEAR(norm(sim->particles().force[i] - dot(sim->particles().force[i], kN) * kN), 0.0,
              1e-12 * want);
  const std::uint8_t state = sim->forces().pair_forces().state[0];
  EXPECT_TRUE(state & engine::kPairContact);
  EXPECT_TRUE(state & engine::kPairRepulsion);
}

TEST(Repulsion, ItsStressIsMinusRTimesFAndEntersEtaRSigmaAndPressure) {
  engine::Parameters p = repulsive(false);
  p.shear.rate = 1e-3;
  const double h = 0.03, d = kAi + kAj + h;
  auto sim = testing_support::make_sim(p, pair_at_gap(h), kL);
  const auto st = engine::compute_stress(*sim);
  // r = d n from j to i, F on i = f n: sigma^R_ab = -(1/V) d f n_a n_b.
  const double f = amplitude() * std::exp(-h / kLambda);
  const double n[3] = {kN.x, kN.y, kN.z};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      // (the gap from positions near 15, each to its rounding 1.8e-15, over lambda = 0.02: the
      // exponential to ~1e-13)
      EXPECT_NEAR(st.repulsion(a, b), -d * f * n[a] * n[b] / kV, 1e-12 * d * f / kV);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_EQ(st.contact(a, b), 0.0);
  const engine::ThermoSample s = engine::compute_thermo(*sim);
  const double scale = 1.0 / (p.fluid.viscosity * p.shear.rate);
  EXPECT_DOUBLE_EQ(s.eta_r_repulsion, st.repulsion(0, 1) * scale);
  EXPECT_DOUBLE_EQ(s.eta_r, 1.0 + s.eta_r_contact + s.eta_r_hydro + s.eta_r_repulsion);
  EXPECT_LT(s.eta_r_repulsion, 0.0);  // a pair along (0.6, 0.8) pushes against the shear
  const double hydro_p = -(st.hydro.trace()) / 3.0;
  EXPECT_NEAR(s.pressure, hydro_p - st.repulsion.trace() / 3.0, 1e-14 * std::abs(s.pressure));
  EXPECT_GT(s.pressure, hydro_p);  // a repulsion adds pressure
}

TEST(Repulsion, ItsPotentialIsMinusTheIntegralOfItsForce) {
  const engine::RepulsionModel m{kF0, kLambda, 7.0, 1.0};
  const double amp = engine::repulsion_amplitude(m, kAi, kAj);
  EXPECT_DOUBLE_EQ(amp, amplitude());
  EXPECT_EQ(engine::repulsion_energy(m, amp, m.gap_cut()), 0.0);
  // (not across h = 0, where the curvature jumps: a central difference is off by F dh/(4 lambda))
  for (double h : {-0.01, -1e-4, 1e-4, 0.01, 0.05, 0.12}) {
    const double dh = 1e-6;
    const double slope =
        -(engine::repulsion_energy(m, amp, h + dh) - engine::repulsion_energy(m, amp, h - dh)) /
        (2 * dh);
    EXPECT_NEAR(slope, engine::repulsion_magnitude(amp, kLambda, h), 1e-6 * amp) << h;
  }
}

// Head on, with no friction, lubrication or shear and a fluid of 1e-9 the viscosity: the small
// sphere runs at the large one, is turned back by the repulsion before touching, and the kinetic
// energy plus the repulsion's potential stays what it was.
TEST(Repulsion, IsConservativeInAHeadOnBounce) {
  engine::Parameters p = repulsive(false);
  p.fluid.viscosity = 1e-10;
  p.contact.friction = 0.0;
  const double v = 0.1;  // approaching along -n
  auto sim = testing_support::make_sim(p, pair_at_gap(0.13, -v * kN), kL);
  const engine::RepulsionModel m{kF0, kLambda, 7.0, 1.0};
  auto energy = [&] {
    const auto& s = sim->particles();
    double e = 0.0;
    for (std::size_t k = 0; k < 2; ++k) e += 0.5 * s.mass[k] * norm2(s.velocity[k]);
    const double h = norm(s.position[0] - s.position[1]) - kAi - kAj;
    return e + engine::repulsion_energy(m, amplitude(), h);
  };
  const double e0 = energy();
  double h_min = 1.0, e_drift = 0.0;
  for (int k = 0; k < 3000; ++k) {
    sim->run_steps(1);
    const auto& s = sim->particles();
    h_min = std::min(h_min, norm(s.position[0] - s.position[1]) - kAi - kAj);
    e_drift = std::max(e_drift, std::abs(energy() - e0));
  }
  EXPECT_GT(h_min, 0.0);  // never touched
  EXPECT_LT(h_min, 0.05);
  const std::size_t i = index_of_radius(*sim, kAi);
  EXPECT_GT(dot(sim->particles().velocity[i] - sim->particles().velocity[1 - i], kN), 0.0);
  EXPECT_LT(e_drift, 1e-4 * e0);
}

// A pair listed in the skin at the build, then moving into the range without a rebuild (the far
// segments of the list): it feels the repulsion.
TEST(Repulsion, APairFromTheSkinFeelsItWithoutARebuild) {
  for (bool lubrication : {true, false}) {
    engine::Parameters p = repulsive(lubrication);
    p.fluid.viscosity = 1e-10;
    auto sim = testing_support::make_sim(p, pair_at_gap(0.16, -0.5 * kN), kL);
    ASSERT_EQ(sim->pairs().size(), 1u);
    const std::int64_t builds = sim->neighbor_builds();
    sim->run_steps(40);  // moves by ~0.04
    ASSERT_EQ(sim->neighbor_builds(), builds);
    const auto& s = sim->particles();
    const std::size_t i = index_of_radius(*sim, kAi);
    const Vec3 r = s.position[i] - s.position[1 - i];
    const double h = norm(r) - kAi - kAj;
    ASSERT_LT(h, 0.14);
    EXPECT_TRUE(sim->forces().pair_forces().state[0] & engine::kPairRepulsion) << lubrication;
    const Vec3 f = sim->forces().repulsion_force(s, sim->pairs(), sim->box(), 0);
    EXPECT_NEAR(norm(f), amplitude() * std::exp(-h / kLambda), 1e-12 * amplitude());
  }
}

TEST(Repulsion, AStifferRepulsionTakesASmallerTimeStepAndOffChangesNothing) {
  engine::Parameters off;
  engine::Parameters weak = off, stiff = off;
  weak.repulsion.force = 1.0;
  stiff.repulsion.force = 1e5;
  EXPECT_EQ(engine::default_time_step(weak), engine::default_time_step(off));
  EXPECT_LT(engine::default_time_step(stiff), engine::default_time_step(off));
  EXPECT_LT(engine::stable_time_step_limit(stiff), engine::stable_time_step_limit(off));
  // t_R = min over size pairs of pi sqrt(m_red lambda / F_amp): the small pair (the lightest,
  // with the smallest amplitude, gives pi sqrt((m_s/2) lambda / (F_R0/2))).
  const double ms = engine::sphere_mass(1.0, 1.0);
  const double want = M_PI * std::sqrt(0.5 * ms * 0.02 / (0.5 * 1e5));
  EXPECT_NEAR(engine::time_scales(stiff).repulsion, want, 1e-12 * want);
  EXPECT_DOUBLE_EQ(engine::default_time_step(stiff), 0.45 * want / 10.0);
}

TEST(Repulsion, KeysDefaultOffAndBadValuesNameTheKey) {
  const engine::Parameters d = io::parse_config("", "t", {});
  EXPECT_EQ(d.repulsion.force, 0.0);
  EXPECT_EQ(d.repulsion.length, 0.02);
  EXPECT_EQ(d.repulsion.cutoff, 7.0);
  const engine::Parameters q =
      io::parse_config("", "t", {"repulsion.force=3", "repulsion.length=0.05"});
  EXPECT_EQ(q.repulsion.force, 3.0);
  EXPECT_EQ(q.repulsion.length, 0.05);
  for (const char* bad : {"repulsion.force=-1", "repulsion.length=0", "repulsion.cutoff=-2"}) {
    const engine::Parameters b = io::parse_config("", "t", {bad});
    try {
      engine::Simulation::validate(b);
      ADD_FAILURE() << bad << " accepted";
    } catch (const InputError& e) {
      const std::string key = std::string(bad).substr(0, std::string(bad).find('='));
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace densa
