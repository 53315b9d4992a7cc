// The force pass's record of what its threads spent waiting for one another (engine::TeamWaits,
// ForceCompute::team_waits): nothing with one thread; with two threads and a lopsided split of
// the pair list, the thread with the small share waits at the barrier after the pair pass for
// most of that pass.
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
  const engine::TeamWaits& w = sim.forces().team_waits();
  EXPECT_EQ(w.team_seconds, 0.0);
  EXPECT_EQ(w.total(), 0.0);
  EXPECT_EQ(w.share(), 0.0);
  EXPECT_TRUE(sim.forces().thread_phases().empty());
}

// Each thread's parts (engine::ThreadPhases): with 95 % of the pairs, thread 0's pair pass is the
// long one; the threads' waits add up to the team's, and every thread's parts and waits fit in
// the team's time.
TEST(TeamWaits, EachThreadsPartsShowWhichThreadWasLate) {
  omp_set_num_threads(2);
  engine::Simulation sim(system_of(2000));
  const engine::TeamWaits before = sim.forces().team_waits();
  const std::vector<engine::ThreadPhases> phases_before = sim.forces().thread_phases();
  sim.set_pair_shares({0.95, 0.05});
  sim.run_steps(15);
  const std::vector<engine::ThreadPhases>& now = sim.forces().thread_phases();
  ASSERT_EQ(now.size(), 2u);
  const engine::TeamWaits w = sim.forces().team_waits().since(before);
  engine::ThreadPhases t[2];
  for (std::size_t r = 0; r < 2; ++r)
    t[r] = now[r].since(r < phases_before.size() ? phases_before[r] : engine::ThreadPhases{});
  // 19 times the pairs (no tighter claim on times: other processes may hold a core a while).
  EXPECT_GT(t[0].pairs, t[1].pairs);
  EXPECT_NEAR(t[0].wait_after_pairs + t[1].wait_after_pairs, w.after_pairs, 1e-9);
  EXPECT_NEAR(t[0].wait_after_opening + t[1].wait_after_opening, w.after_opening, 1e-9);
  EXPECT_NEAR(t[0].wait_at_end + t[1].wait_at_end, w.at_end, 1e-9);
  for (const engine::ThreadPhases& p : t) {
    EXPECT_GT(p.opening, 0.0);
    EXPECT_GT(p.particles, 0.0);
    const double all = p.opening + p.pairs + p.particles + p.wait_after_opening +
                       p.wait_after_pairs + p.wait_at_end;
    EXPECT_LE(all, 0.5 * w.team_seconds * 1.001);
  }
}

TEST(TeamWaits, TheThreadWithTheSmallShareWaitsAfterThePairPass) {
  omp_set_num_threads(2);
  engine::Simulation sim(system_of(2000));
  const engine::TeamWaits before = sim.forces().team_waits();
  const std::vector<engine::ThreadPhases> phases_before = sim.forces().thread_phases();
  const double pair_before = sim.timers().pair;
  // 95 % of the pairs for thread 0, 5 % for thread 1: thread 1 waits after every pair pass for
  // as long as thread 0's pass is longer than its own, since the barrier after the drift starts
  // them together (step by step: inside a batch the pass starts at the region's fork, which
  // wakes the threads at times of their own, milliseconds apart on a loaded machine). This
  // holds whether or not a balance window closes and moves the shares before the end (it
  // closes after 20 evaluations, or sooner once they took 20 ms, as under a sanitizer).
  sim.set_pair_shares({0.95, 0.05});
  for (int k = 0; k < 15; ++k) sim.step();
  ASSERT_EQ(sim.forces().pair_ranges().ranges(), 2u);
  const engine::TeamWaits w = sim.forces().team_waits().since(before);
  const double pair_seconds = sim.timers().pair - pair_before;
  ASSERT_GT(pair_seconds, 0.0);
  const std::vector<engine::ThreadPhases>& now = sim.forces().thread_phases();
  ASSERT_EQ(now.size(), 2u);
  engine::ThreadPhases t[2];
  for (std::size_t r = 0; r < 2; ++r)
    t[r] = now[r].since(r < phases_before.size() ? phases_before[r] : engine::ThreadPhases{});
  ASSERT_GT(t[0].pairs, t[1].pairs);
  EXPECT_GT(t[1].wait_after_pairs, 0.5 * (t[0].pairs - t[1].pairs))
      << "thread 1 waited " << t[1].wait_after_pairs << " s; the pair passes took " << t[0].pairs
      << " and " << t[1].pairs << " s";
  EXPECT_GE(w.after_pairs, t[1].wait_after_pairs);
  // Two threads' time in the regions, and the waits inside it.
  EXPECT_GT(w.team_seconds, 2.0 * t[0].pairs);
  EXPECT_GE(w.after_opening, 0.0);
  EXPECT_GE(w.at_end, 0.0);
  EXPECT_LE(w.total(), w.team_seconds);
  EXPECT_GT(w.share(), 0.0);
  EXPECT_LT(w.share(), 1.0);
}

}  // namespace
}  // namespace densa
