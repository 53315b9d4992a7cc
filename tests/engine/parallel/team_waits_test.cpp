// The force pass's record of what its threads spent waiting for one another (engine::TeamWaits,
// ForceCompute::team_waits) and of each thread's parts (engine::ThreadPhases): its bookkeeping,
// which holds however long each part takes. Nothing with one thread; with two, every part and
// wait is a duration, the threads' waits add up to the team's, and each thread's parts and waits
// fit, one after the other, in the regions the team ran. How long one thread waits for the other
// is a measurement, not a property: bench/engine_bench.cpp's BM_StepLopsidedShares gives it.
#include <gtest/gtest.h>
#include <omp.h>

#include "engine/simulation.hpp"

namespace densa {
namespace {

engine::Parameters system_of(std::int64_t n) {
  engine::Parameters p;
  p.system.n = n;
  p.system.phi = 0.55;
  p.active.fraction = 0.3;
  p.active.force = 1.0;
  return p;
}

TEST(TeamWaits, NoneWithOneThread) {
  omp_set_num_threads(1);
  engine::Simulation sim(system_of(2000));
  sim.run_steps(10);
  const engine::TeamWaits& w = sim.forces().timing().team_waits();
  EXPECT_EQ(w.team_seconds, 0.0);
  EXPECT_EQ(w.total(), 0.0);
  EXPECT_EQ(w.share(), 0.0);
  EXPECT_TRUE(sim.forces().timing().thread_phases().empty());
}

// Steps one at a time and in a batch (whose particle passes also take the next drift), with a
// lopsided split of the pair list, so that the waits are not all zero.
TEST(TeamWaits, TheThreadsPartsAndWaitsAddUpToTheTeamsTime) {
  omp_set_num_threads(2);
  engine::Simulation sim(system_of(2000));
  const engine::TeamWaits before = sim.forces().timing().team_waits();
  const std::vector<engine::ThreadPhases> phases_before = sim.forces().timing().thread_phases();
  sim.set_pair_shares({0.95, 0.05});
  const double from = omp_get_wtime();
  for (int k = 0; k < 5; ++k) sim.step();
  sim.run_steps(10);
  const double wall = omp_get_wtime() - from;
  ASSERT_EQ(sim.forces().pair_ranges().ranges(), 2u);
  const std::vector<engine::ThreadPhases>& now = sim.forces().timing().thread_phases();
  ASSERT_EQ(now.size(), 2u);
  const engine::TeamWaits w = sim.forces().timing().team_waits().since(before);
  engine::ThreadPhases t[2];
  for (std::size_t r = 0; r < 2; ++r)
    t[r] = now[r].since(r < phases_before.size() ? phases_before[r] : engine::ThreadPhases{});
  // The team's waits are its threads' waits.
  EXPECT_NEAR(t[0].wait_after_opening + t[1].wait_after_opening, w.after_opening, 1e-12);
  EXPECT_NEAR(t[0].wait_after_pairs + t[1].wait_after_pairs, w.after_pairs, 1e-12);
  EXPECT_NEAR(t[0].wait_at_end + t[1].wait_at_end, w.at_end, 1e-12);
  EXPECT_DOUBLE_EQ(w.total(), w.after_opening + w.after_pairs + w.at_end);
  // Two threads in regions that lie inside the 15 steps.
  EXPECT_GT(w.team_seconds, 0.0);
  EXPECT_LE(w.team_seconds, 2.0 * wall);
  EXPECT_LE(w.total(), w.team_seconds);
  EXPECT_GE(w.share(), 0.0);
  EXPECT_LE(w.share(), 1.0);
  EXPECT_DOUBLE_EQ(w.share(), w.total() / w.team_seconds);
  for (const engine::ThreadPhases& p : t) {
    for (double part : {p.opening, p.pairs, p.particles}) EXPECT_GT(part, 0.0);
    for (double wait : {p.wait_after_opening, p.wait_after_pairs, p.wait_at_end})
      EXPECT_GE(wait, 0.0);
    // Each thread's parts and waits follow one another inside the regions: together at most
    // the regions' time (the team's seconds over its two threads).
    const double all = p.opening + p.pairs + p.particles + p.wait_after_opening +
                       p.wait_after_pairs + p.wait_at_end;
    EXPECT_LE(all, 0.5 * w.team_seconds * (1 + 1e-12));
  }
}

// since() is the difference field by field, and a record never decreases.
TEST(TeamWaits, RecordsOnlyGrowAndSinceIsTheirDifference) {
  omp_set_num_threads(2);
  engine::Simulation sim(system_of(2000));
  const engine::TeamWaits a = sim.forces().timing().team_waits();
  const std::vector<engine::ThreadPhases> pa = sim.forces().timing().thread_phases();
  sim.run_steps(5);
  const engine::TeamWaits b = sim.forces().timing().team_waits();
  const engine::TeamWaits d = b.since(a);
  EXPECT_EQ(d.after_opening, b.after_opening - a.after_opening);
  EXPECT_EQ(d.after_pairs, b.after_pairs - a.after_pairs);
  EXPECT_EQ(d.at_end, b.at_end - a.at_end);
  EXPECT_EQ(d.team_seconds, b.team_seconds - a.team_seconds);
  EXPECT_GE(d.after_opening, 0.0);
  EXPECT_GE(d.after_pairs, 0.0);
  EXPECT_GE(d.at_end, 0.0);
  EXPECT_GT(d.team_seconds, 0.0);
  const std::vector<engine::ThreadPhases>& pb = sim.forces().timing().thread_phases();
  ASSERT_EQ(pb.size(), 2u);
  for (std::size_t r = 0; r < pb.size(); ++r) {
    const engine::ThreadPhases q = pb[r].since(r < pa.size() ? pa[r] : engine::ThreadPhases{});
    for (double part :
         {q.opening, q.pairs, q.particles, q.wait_after_opening, q.wait_after_pairs, q.wait_at_end})
      EXPECT_GE(part, 0.0);
  }
}

}  // namespace
}  // namespace densa
