// The activity's options (docs/model.md, "Activity"): the Poisson clock's runs are exponential
// with mean tau_p where the fixed clock's are tau_p exactly; with the Poisson clock and the
// zero net force a run is still the same bits on any thread count and step by step or in a
// batch; bad values are refused naming the key. (Their free-particle results:
// tests/engine/physics/free_swimmers_test.cpp.)
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <string>

#include "engine/errors.hpp"
#include "engine/observables/stress.hpp"
#include "engine/physics/activity.hpp"
#include "engine/simulation.hpp"

namespace densa {
namespace {

using engine::Vec3;

// The lengths of the runs of 50 particles over 400 tau_p, from their clocks stepped by
// tau_p / 1000 (a run's length to that resolution).
std::vector<double> run_lengths(const std::string& clock) {
  engine::ActiveParams a;
  a.fraction = 1.0;
  a.force = 1.0;
  a.persistence = 2.0;
  a.clock = clock;
  const engine::Activity act(a, 11, 0.0);
  std::vector<double> lengths;
  const double dt = 2e-3;
  for (std::int64_t id = 0; id < 50; ++id) {
    engine::TumbleClock c;
    Vec3 origin{};
    double last = -1.0;
    for (int step = 0; step <= 400000; ++step) {
      const double t = dt * step;
      const std::int64_t before = c.index;
      act.run_direction(id, act.runs_since_start(t), c, origin, [] { return Vec3{}; });
      if (step > 0 && c.index != before) {
        if (last >= 0.0) lengths.push_back(t - last);
        last = t;
      }
    }
  }
  return lengths;
}

TEST(ActivityOptions, PoissonRunsAreExponentialWithMeanTauFixedRunsAreTau) {
  const double tau = 2.0;
  const auto poisson = run_lengths("poisson");
  ASSERT_GT(poisson.size(), 8000u);
  double mean = 0.0, beyond = 0.0, square = 0.0;
  for (double w : poisson) {
    mean += w;
    square += w * w;
    beyond += w > tau;
  }
  const auto n = static_cast<double>(poisson.size());
  mean /= n;
  beyond /= n;
  square /= n;
  // Exponential: mean tau (standard deviation tau), <w^2> = 2 tau^2, P(w > tau) = 1/e. The
  // lengths are seen to 2e-3 tau (the clock's resolution here), and as many as 50 in a step of
  // two tumbles are seen as one run (a fraction 1e-3 of them): well inside four standard errors.
  EXPECT_NEAR(mean, tau, 4.0 * tau / std::sqrt(n));
  EXPECT_NEAR(square, 2.0 * tau * tau, 4.0 * std::sqrt(20.0) * tau * tau / std::sqrt(n));
  const double e1 = std::exp(-1.0);
  EXPECT_NEAR(beyond, e1, 4.0 * std::sqrt(e1 * (1 - e1) / n));
  for (double w : run_lengths("fixed")) ASSERT_NEAR(w, tau, 2.1e-3);
}

engine::Parameters poisson_zero_force_system() {
  engine::Parameters p;
  p.system.n = 300;
  p.system.phi = 0.55;
  p.shear.rate = 1e-3;
  p.active.fraction = 0.3;
  p.active.force = 1.0;
  p.active.persistence = 0.05;
  p.active.clock = "poisson";
  p.active.zero_net_force = true;
  return p;
}

bool bitwise_equal(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
}

TEST(ActivityOptions, PoissonClockAndZeroNetForceGiveTheSameBitsOnAnyThreadCount) {
  const int before = omp_get_max_threads();
  std::vector<std::vector<Vec3>> positions, run_origins;
  std::vector<double> swim;
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    engine::Simulation sim(poisson_zero_force_system());
    sim.run_steps(600);
    positions.push_back(sim.particles().position);
    run_origins.push_back(sim.particles().run_origin);
    swim.push_back(engine::compute_stress(sim).active(0, 1));
  }
  // One step at a time rather than in a batch.
  omp_set_num_threads(2);
  engine::Simulation single(poisson_zero_force_system());
  for (int k = 0; k < 600; ++k) single.step();
  positions.push_back(single.particles().position);
  run_origins.push_back(single.particles().run_origin);
  swim.push_back(engine::compute_stress(single).active(0, 1));
  omp_set_num_threads(before);
  for (std::size_t k = 1; k < positions.size(); ++k) {
    EXPECT_TRUE(bitwise_equal(positions[0], positions[k])) << k;
    EXPECT_TRUE(bitwise_equal(run_origins[0], run_origins[k])) << k;
    EXPECT_EQ(swim[0], swim[k]) << k;
  }
  EXPECT_NE(swim[0], 0.0);
}

// The active forces of a zero-net-force run add up to zero at every step, though the run has
// more than 90 active particles at different points of their runs.
TEST(ActivityOptions, ZeroNetForceActiveForcesAddUpToZero) {
  engine::Simulation sim(poisson_zero_force_system());
  const auto& p = sim.particles();
  for (int step = 0; step < 50; ++step) {
    sim.step();
    const auto& act = sim.activity();
    const double runs = act.runs_since_start(sim.time());
    Vec3 sum{}, plain{};
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.active[i]) continue;
      const Vec3 e = act.direction_at(p.id[i], runs, p.tumble[i]);
      sum += act.force() * (e - act.mean_direction());
      plain += act.force() * e;
    }
    ASSERT_LT(norm(sum), 1e-12 * norm(plain));
    ASSERT_GT(norm(plain), 1.0);  // what the option takes away: F_a sqrt(90) or so
  }
}

TEST(ActivityOptions, BadClockOrPhaseIsRefusedNamingTheKey) {
  engine::Parameters p;
  p.active.fraction = 0.3;
  p.active.force = 1.0;
  p.active.clock = "exponential";
  try {
    engine::Simulation::validate(p);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("active.clock"), std::string::npos) << e.what();
  }
  p.active.clock = "poisson";
  p.active.phase = "synchronous";
  try {
    engine::Simulation::validate(p);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("active.phase"), std::string::npos) << e.what();
  }
  p.active.phase = "random";
  EXPECT_NO_THROW(engine::Simulation::validate(p));
}

}  // namespace
}  // namespace densa
