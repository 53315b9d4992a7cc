// SpinBarrier (engine/spin_barrier.hpp), the step's barrier between the pair pass and the
// particle pass: no thread leaves before all arrived, and what each wrote before is what the
// others read after, round after round; and the serial path of a step (a team of one) passes.
#include <gtest/gtest.h>
#include <omp.h>

#include <vector>

#include "engine/spin_barrier.hpp"

namespace densa {
namespace {

// Rounds of: write my slot, barrier, read every slot, barrier.
int wrong_reads(int team_size, int rounds) {
  engine::SpinBarrier barrier;
  std::vector<long> slot(static_cast<std::size_t>(team_size), -1);
  int wrong = 0;
#pragma omp parallel num_threads(team_size) reduction(+ : wrong)
  {
    const int me = omp_get_thread_num();
    const int team = omp_get_num_threads();
    for (int round = 0; round < rounds; ++round) {
      slot[static_cast<std::size_t>(me)] = round * team + me;
      barrier.wait(team);
      for (int t = 0; t < team; ++t)
        if (slot[static_cast<std::size_t>(t)] != round * team + t) ++wrong;
      barrier.wait(team);  // nobody writes the next round before all have read this one
    }
  }
  return wrong;
}

TEST(SpinBarrier, EveryThreadSeesWhatEveryOtherWroteBeforeIt) {
  EXPECT_EQ(wrong_reads(2, 5000), 0);
  // More threads than this machine's cores: a descheduled thread, the yielding path.
  EXPECT_EQ(wrong_reads(3, 100), 0);
}

TEST(SpinBarrier, ATeamOfOnePassesAndACopyStartsAtRest) {
  engine::SpinBarrier barrier;
  for (int round = 0; round < 3; ++round) barrier.wait(1);
  engine::SpinBarrier copy = barrier;
  copy.wait(1);
  SUCCEED();
}

}  // namespace
}  // namespace densa
