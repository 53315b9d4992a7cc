// Free run-and-tumble spheres (docs/model.md, "Activity" and "Stress and observables") against
// their exact results with the particle's inertia, for both tumble clocks: the mean-square
// displacement, the swim pressure and, with it, the kinetic (Reynolds) pressure. A sphere of
// mass m and drag zeta = 6 pi eta a pushed by F_a e(t) has velocity
//   u(t) = v0 int_0^inf mu exp(-mu s) e(t - s) ds,   v0 = F_a / zeta, mu = 1/tau_m, tau_m = m/zeta,
// so with the direction correlation C_e(s) = <e(0).e(s)>, max(0, 1 - s/tau) for the fixed clock
// (random phases) and exp(-s/tau) for the Poisson clock,
//   C_u(s) = v0^2 int C_e(s - b) (mu/2) exp(-mu |b|) db,   MSD(t) = 2 int_0^t (t - s) C_u(s) ds,
// whose long-time slope is 6 D with D = v0^2 tau / 6 (fixed) or v0^2 tau / 3 (Poisson), whatever
// tau_m. The swim pressure Pi = (n F_a / 3) <e.dr> (dr since the run began) and the kinetic
// pressure (n m / 3) <|u|^2> are, with x = tau_m / tau,
//   fixed:   Pi = (n F_a v0 / 3) (tau/2 - tau_m + tau_m x (1 - exp(-1/x))),
//            Pi_kin = (n m v0^2 / 3) (1 - x (1 - exp(-1/x))),
//   Poisson: Pi = (n F_a v0 / 3) tau / (1 + x),  Pi_kin = (n m v0^2 / 3) / (1 + x),
// and in both Pi + Pi_kin = n zeta D (Takatori & Brady 2017: the swim and Reynolds stresses
// share what inertia moves between them). The tolerances are four standard errors of the
// measured means, plus 1 % for the time step's error in the drag relaxation
// (dt / tau_m = 1/60).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "engine/observables/stress.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Vec3;

constexpr double kTau = 1.0;        // tau_p
constexpr double kForce = 1.0;      // F_a
constexpr double kViscosity = 0.1;  // eta_f; a = 1
constexpr double kTauM = 0.3;       // m / zeta
constexpr double kDt = 0.005;
constexpr double kZeta = 6 * M_PI * kViscosity;
constexpr double kV0 = kForce / kZeta;

double direction_correlation(bool poisson, double s) {
  s = std::abs(s);
  return poisson ? std::exp(-s / kTau) : std::max(0.0, 1.0 - s / kTau);
}

// Simpson's rule on [a, b] with n (even) intervals.
template <class F>
double simpson(const F& f, double a, double b, int n) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int k = 1; k < n; ++k) s += (k % 2 ? 4.0 : 2.0) * f(a + k * h);
  return s * h / 3.0;
}

// C_u(s) by quadrature, split where the integrand has a kink (b = 0, s, s - tau, s + tau).
double velocity_correlation(bool poisson, double s) {
  const double mu = 1.0 / kTauM, reach = 40.0 * kTauM + 2.0 * kTau;
  std::vector<double> cuts = {-reach, 0.0, s, s - kTau, s + kTau, reach + s};
  std::sort(cuts.begin(), cuts.end());
  auto integrand = [&](double b) {
    return direction_correlation(poisson, s - b) * 0.5 * mu * std::exp(-mu * std::abs(b));
  };
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double length = cuts[k + 1] - cuts[k];
    if (length > 0.0)
      sum += simpson(integrand, cuts[k], cuts[k + 1],
                     2 * std::max(20, static_cast<int>(std::ceil(length / 0.004))));
  }
  return kV0 * kV0 * sum;
}

double msd_theory(bool poisson, double t) {
  return 2.0 *
         simpson([&](double s) { return (t - s) * velocity_correlation(poisson, s); }, 0.0, t, 200);
}

double diffusivity(bool poisson) { return kV0 * kV0 * kTau / (poisson ? 3.0 : 6.0); }

// <e.dr> / v0 and <|u|^2> / v0^2.
double run_displacement_theory(bool poisson) {
  const double x = kTauM / kTau;
  return poisson ? kTau / (1.0 + x) : kTau / 2.0 - kTauM + kTauM * x * (1.0 - std::exp(-1.0 / x));
}
double mean_square_speed_theory(bool poisson) {
  const double x = kTauM / kTau;
  return poisson ? 1.0 / (1.0 + x) : 1.0 - x * (1.0 - std::exp(-1.0 / x));
}

struct MeanAndError {
  double mean = 0.0, err = 0.0;
};
MeanAndError mean_and_error(const std::vector<double>& v) {
  MeanAndError m;
  for (double x : v) m.mean += x;
  m.mean /= static_cast<double>(v.size());
  double var = 0.0;
  for (double x : v) var += (x - m.mean) * (x - m.mean);
  var /= static_cast<double>(v.size() - 1);
  m.err = std::sqrt(var / static_cast<double>(v.size()));
  return m;
}

engine::Parameters free_swimmer_params(const std::string& clock) {
  engine::Parameters p;
  p.shear.rate = 0.0;
  p.fluid.viscosity = kViscosity;
  p.system.density = kTauM * kZeta / (4.0 / 3.0 * M_PI);  // m / zeta = tau_m for a = 1
  p.lubrication.enabled = false;
  p.active.fraction = 1.0;
  p.active.force = kForce;
  p.active.persistence = kTau;
  p.active.clock = clock;
  p.run.dt = kDt;
  p.run.force = true;
  return p;
}

// These runs are long and their results do not depend on the thread count: one thread, which a
// loaded machine does not keep waiting for a second (restored at the end).
struct OneThread {
  int before = omp_get_max_threads();
  OneThread() { omp_set_num_threads(1); }
  ~OneThread() { omp_set_num_threads(before); }
};

std::vector<Vec3> unwrapped_by_id(const engine::Simulation& sim) {
  const auto& p = sim.particles();
  std::vector<Vec3> r(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    r[static_cast<std::size_t>(p.id[i])] = sim.box().unwrap(p.position[i], p.image[i]);
  return r;
}

// 343 spheres 20 radii apart (hardly an encounter in the run), stationary after 3 time units
// (10 tau_m; the random phases and the memoryless clock make the tumbles stationary from the
// start); then 40 time units: positions every 0.25, pressures every 0.05.
struct Measured {
  double number_density = 0.0, mass = 0.0;
  std::vector<std::vector<Vec3>> snapshots;  // by id, every kSnapshotSteps
  std::vector<double> swim, kinetic;         // kBlocks block means of 5 time units
};
constexpr int kSnapshotSteps = 50;
constexpr int kSampleSteps = 10;
constexpr int kBlocks = 8;
constexpr double kBlockTime = 5.0;

const Measured& measured(const std::string& clock) {
  static std::map<std::string, Measured> cache;
  auto found = cache.find(clock);
  if (found != cache.end()) return found->second;
  const OneThread one;
  Measured m;
  const engine::Parameters p = free_swimmer_params(clock);
  const int per_side = 7;
  const double spacing = 20.0, L = per_side * spacing;
  auto sim = testing_support::make_sim(p, testing_support::cubic_lattice(per_side, spacing), L);
  for (auto& a : sim->particles().active) a = 1;
  sim->refresh();
  m.mass = sim->particles().mass[0];
  m.number_density = static_cast<double>(sim->particles().size()) / sim->box().volume();
  const auto settle = static_cast<int>(std::lround(3.0 / kDt));
  sim->run_steps(settle);
  const auto per_block = static_cast<int>(std::lround(kBlockTime / kDt));
  m.snapshots.push_back(unwrapped_by_id(*sim));
  for (int block = 0; block < kBlocks; ++block) {
    double swim = 0.0, kinetic = 0.0;
    int samples = 0;
    for (int step = 1; step <= per_block; ++step) {
      sim->step();
      if (step % kSnapshotSteps == 0) m.snapshots.push_back(unwrapped_by_id(*sim));
      if (step % kSampleSteps != 0) continue;
      swim += engine::pressure_of(engine::compute_stress(*sim).active);
      double u2 = 0.0;
      for (const Vec3& u : sim->particles().velocity) u2 += norm2(u);
      kinetic += m.mass * u2 / (3.0 * sim->box().volume());
      ++samples;
    }
    m.swim.push_back(swim / samples);
    m.kinetic.push_back(kinetic / samples);
  }
  return cache.emplace(clock, std::move(m)).first->second;
}

class FreeSwimmers : public testing::TestWithParam<std::string> {
 protected:
  bool poisson() const { return GetParam() == "poisson"; }
};

// The quadrature behind the theory: C_u(0) is the closed-form <|u|^2>, and for the Poisson
// clock C_u(s) = v0^2 mu (mu e^{-s/tau} - (1/tau) e^{-mu s}) / (mu^2 - 1/tau^2).
TEST_P(FreeSwimmers, TheVelocityCorrelationQuadratureIsExact) {
  EXPECT_NEAR(velocity_correlation(poisson(), 0.0) / (kV0 * kV0),
              mean_square_speed_theory(poisson()), 1e-8);
  if (poisson()) {
    const double mu = 1.0 / kTauM, lambda = 1.0 / kTau;
    for (double s : {0.1, 0.5, 2.0})
      EXPECT_NEAR(velocity_correlation(true, s) / (kV0 * kV0),
                  mu * (mu * std::exp(-lambda * s) - lambda * std::exp(-mu * s)) /
                      (mu * mu - lambda * lambda),
                  1e-8);
  }
  // Long times: the slope is 6 D.
  EXPECT_NEAR((msd_theory(poisson(), 30.0) - msd_theory(poisson(), 20.0)) / 10.0,
              6.0 * diffusivity(poisson()), 1e-3 * 6.0 * diffusivity(poisson()));
}

// MSD(t) from the unwrapped positions: per particle over 8 windows of 5 time units, then the
// mean and its standard error over the 343 independent particles.
TEST_P(FreeSwimmers, MeanSquareDisplacementMatchesTheRunAndTumbleResultWithInertia) {
  const Measured& m = measured(GetParam());
  const std::size_t windows = kBlocks, per_window = m.snapshots.size() / windows;
  for (int lag : {1, 2, 4, 8, 20}) {  // 0.25 to 5 time units
    const double t = lag * kSnapshotSteps * kDt;
    std::vector<double> per_particle(m.snapshots[0].size(), 0.0);
    for (std::size_t w = 0; w < windows; ++w) {
      const auto& from = m.snapshots[w * per_window];
      const auto& to = m.snapshots[w * per_window + static_cast<std::size_t>(lag)];
      for (std::size_t i = 0; i < from.size(); ++i)
        per_particle[i] += norm2(to[i] - from[i]) / static_cast<double>(windows);
    }
    const MeanAndError msd = mean_and_error(per_particle);
    const double theory = msd_theory(poisson(), t);
    EXPECT_NEAR(msd.mean, theory, 4.0 * msd.err + 0.01 * theory) << "t = " << t;
  }
  // The clocks' diffusivities differ by 2: the Poisson clock's MSD at t = 5 is far above the
  // fixed clock's theory, or the other way round.
  const double t = 20 * kSnapshotSteps * kDt;
  EXPECT_GT(std::abs(msd_theory(true, t) - msd_theory(false, t)), 0.3 * msd_theory(false, t));
}

// The swim pressure -tr(sigma^a)/3 and the kinetic pressure, means and standard errors of 8
// block means of 5 time units.
TEST_P(FreeSwimmers, SwimPressureMatchesTheRunAndTumbleResultWithInertia) {
  const Measured& m = measured(GetParam());
  const MeanAndError swim = mean_and_error(m.swim), kinetic = mean_and_error(m.kinetic);
  const double n = m.number_density;
  const double swim_theory = n * kForce * kV0 * run_displacement_theory(poisson()) / 3.0;
  const double kinetic_theory = n * m.mass * kV0 * kV0 * mean_square_speed_theory(poisson()) / 3.0;
  EXPECT_NEAR(swim.mean, swim_theory, 4.0 * swim.err + 0.01 * swim_theory);
  // A precise estimate: each run's displacement is bounded by its length, whatever the time and
  // wherever the particle is (the virial of the positions from a fixed origin is not).
  EXPECT_LT(swim.err, 0.02 * swim_theory);
  EXPECT_NEAR(kinetic.mean, kinetic_theory, 4.0 * kinetic.err + 0.01 * kinetic_theory);
  // Together, n zeta D, as without inertia (Pi_swim = n zeta U0^2 tau_R / 6 for the fixed clock,
  // twice that for the Poisson clock); inertia takes a third or more from the swim pressure.
  const double total = n * kZeta * diffusivity(poisson());
  EXPECT_NEAR(swim.mean + kinetic.mean, total, 4.0 * (swim.err + kinetic.err) + 0.01 * total);
  EXPECT_LT(swim.mean, 0.8 * total);
}

INSTANTIATE_TEST_SUITE_P(Clocks, FreeSwimmers, testing::Values("fixed", "poisson"),
                         [](const testing::TestParamInfo<std::string>& clock) {
                           return clock.param == "fixed" ? std::string("FixedClock")
                                                         : std::string("PoissonClock");
                         });

// Two active and two passive spheres far apart with active.zero_net_force: each active one is
// pushed by F_a (e_1 - e_2)/2 or its opposite, so the active pair's centre does not move and
// each one's MSD is half a free sphere's; the passive ones feel no active force and stay where
// they are. Without the option the centre wanders.
TEST(ZeroNetActiveForce, HoldsTheCentreAndHalvesTheMsdOfTwoActiveSpheres) {
  const OneThread one;
  for (bool zero : {true, false}) {
    SCOPED_TRACE(zero);
    engine::Parameters p = free_swimmer_params("fixed");
    p.active.zero_net_force = zero;
    std::vector<testing_support::Sphere> s(4);
    s[0].position = {15, 15, 15};
    s[1].position = {65, 65, 15};
    s[2].position = {15, 65, 65};
    s[3].position = {65, 15, 65};
    auto sim = testing_support::make_sim(p, s, 100.0);
    auto& ps = sim->particles();
    for (std::size_t i = 0; i < ps.size(); ++i) ps.active[i] = ps.id[i] < 2 ? 1 : 0;
    sim->refresh();
    sim->run_steps(static_cast<int>(std::lround(3.0 / kDt)));
    const double window = 2.0;
    const auto steps = static_cast<int>(std::lround(window / kDt));
    std::vector<double> square;
    double centre_drift = 0.0, passive_drift = 0.0;
    const auto start = unwrapped_by_id(*sim);
    for (int w = 0; w < 400; ++w) {
      const auto from = unwrapped_by_id(*sim);
      sim->run_steps(steps);
      const auto to = unwrapped_by_id(*sim);
      square.push_back(0.5 * (norm2(to[0] - from[0]) + norm2(to[1] - from[1])));
      centre_drift = std::max(centre_drift, norm((to[0] + to[1]) - (start[0] + start[1])));
      passive_drift = std::max(passive_drift, norm(to[2] - start[2]) + norm(to[3] - start[3]));
    }
    if (zero) {
      const MeanAndError msd = mean_and_error(square);
      const double theory = 0.5 * msd_theory(false, window);
      EXPECT_NEAR(msd.mean, theory, 4.0 * msd.err + 0.01 * theory);
      EXPECT_LT(centre_drift, 1e-9);
      EXPECT_LT(passive_drift, 1e-12);
    } else {
      EXPECT_GT(centre_drift, 5.0);
    }
  }
}

}  // namespace
}  // namespace densa
