// The force pass's clocks (engine/force_pass/force_compute.hpp): each thread's busy time in the
// pair pass (its load imbalance), the team's waits and each thread's phases (TeamWaits,
// ThreadPhases), and the wall time of the pair pass and of the particle pass for KernelTimers.
// Nothing here changes a result.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "engine/parallel/kernel_timers.hpp"

namespace densa::engine {

// One thread's times in one evaluation, seconds.
struct ThreadTimes {
  double wait_after_opening = 0.0, wait_after_pairs = 0.0;
  double opening = 0.0, pairs = 0.0, particles = 0.0;
  double done_at = 0.0;  // when the thread's part of the pass ended
};

// Wall seconds of the pair pass and of the particle pass ("reduce" in KernelTimers).
struct PassSeconds {
  double pair = 0.0, reduce = 0.0;
};

class PassTiming {
 public:
  // Busy time of the slowest thread over the mean, minus 1, in the pair pass (0: balanced),
  // accumulated since the last reset_load_balance().
  double pair_load_imbalance() const {
    double sum = 0.0, worst = 0.0;
    int used = 0;
    for (double t : thread_pair_seconds_) {
      if (t <= 0.0) continue;
      sum += t;
      worst = std::max(worst, t);
      ++used;
    }
    return used > 1 ? worst / (sum / used) - 1.0 : 0.0;
  }
  void reset_load_balance() { thread_pair_seconds_.assign(thread_pair_seconds_.size(), 0.0); }

  // What the threads of the force pass's teams spent waiting for one another, since the
  // ForceCompute was made; per thread of the team, its time in each part of the pass (empty until
  // a team ran).
  const TeamWaits& team_waits() const { return team_waits_; }
  const std::vector<ThreadPhases>& thread_phases() const { return thread_phases_; }

  // The pair and particle passes' wall seconds since the last take_seconds().
  PassSeconds take_seconds() {
    const PassSeconds s = seconds_;
    seconds_ = PassSeconds{};
    return s;
  }
  // The last evaluation's time to the end of its opening (and its barrier), and how many threads
  // ran that opening.
  double opening_seconds() const { return opening_seconds_; }
  int opening_team() const { return opening_team_; }

  // ---- written by the force pass
  void reserve(std::size_t threads) {
    if (thread_pair_seconds_.size() < threads) thread_pair_seconds_.resize(threads, 0.0);
  }
  void add_pair_busy(std::size_t thread, double seconds) {
    thread_pair_seconds_[thread] += seconds;
  }
  void set_opening(double seconds, int team) {
    opening_seconds_ = seconds;
    opening_team_ = team;
  }
  void add_seconds(double pair, double reduce) {
    seconds_.pair += pair;
    seconds_.reduce += reduce;
  }
  // A team's evaluation: times_of(r) gives thread r's ThreadTimes; the region took
  // region_seconds and ended at region_to.
  template <class TimesOf>
  void record_team(int team, double region_seconds, double region_to, const TimesOf& times_of) {
    if (thread_phases_.size() < static_cast<std::size_t>(team))
      thread_phases_.resize(static_cast<std::size_t>(team));
    for (int r = 0; r < team; ++r) {
      const ThreadTimes& times = times_of(r);
      const double at_end = std::max(0.0, region_to - times.done_at);
      team_waits_.after_opening += times.wait_after_opening;
      team_waits_.after_pairs += times.wait_after_pairs;
      team_waits_.at_end += at_end;
      ThreadPhases& phases = thread_phases_[static_cast<std::size_t>(r)];
      phases.opening += times.opening;
      phases.pairs += times.pairs;
      phases.particles += times.particles;
      phases.wait_after_opening += times.wait_after_opening;
      phases.wait_after_pairs += times.wait_after_pairs;
      phases.wait_at_end += at_end;
    }
    team_waits_.team_seconds += team * region_seconds;
  }

 private:
  std::vector<double> thread_pair_seconds_;
  TeamWaits team_waits_;
  std::vector<ThreadPhases> thread_phases_;
  PassSeconds seconds_;
  double opening_seconds_ = 0.0;
  int opening_team_ = 1;
};

}  // namespace densa::engine
