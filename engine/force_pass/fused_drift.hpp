// The next step's opening half kick and drift, taken by one force evaluation's particle pass
// right after each particle's closing half kick (Simulation::run_steps; docs/performance.md,
// "The passes over particles"): armed for one evaluation with the drift (the box at that step's
// time) and one result per thread; not taken when the team's largest overlap is above the health
// check's limit (run.max_overlap), so that the state a failure reports is the step's own.
#pragma once

#include <cstddef>

#include "engine/physics/drift_kernel.hpp"

namespace densa::engine {

class FusedDrift {
 public:
  // `drift` and `results` (one per thread) must outlive the next evaluation.
  void arm(const DriftKernel* drift, DriftResult* results, double overlap_limit) {
    drift_ = drift;
    results_ = results;
    limit_ = overlap_limit;
    taken_ = false;
  }
  void disarm() { arm(nullptr, nullptr, 0.0); }
  bool armed() const { return drift_ != nullptr; }
  // Whether the particle pass takes it, the team's largest overlap being `team_overlap`.
  bool takes(double team_overlap) const { return drift_ != nullptr && team_overlap <= limit_; }
  const DriftKernel& kernel() const { return *drift_; }
  void put(std::size_t thread, const DriftResult& result) const { results_[thread] = result; }

  // After the evaluation: whether it was taken, on how many threads; then disarmed.
  void finish(int team, double team_overlap) {
    team_ = team;
    const bool taken = takes(team_overlap);
    disarm();
    taken_ = taken;
  }
  bool taken() const { return taken_; }
  int team() const { return team_; }

 private:
  const DriftKernel* drift_ = nullptr;
  DriftResult* results_ = nullptr;
  double limit_ = 0.0;
  bool taken_ = false;
  int team_ = 1;
};

}  // namespace densa::engine
