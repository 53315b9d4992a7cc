// The opening half kick and drift of velocity Verlet for every particle
// (engine/physics/drift_kernel.hpp for one). It runs on each thread of the force pass's team before
// the pair pass (a ForceCompute::Opening), so that a step opens one parallel region
// (Simulation::step).
#pragma once

#include <functional>
#include <vector>

#include "engine/force_pass/force_compute.hpp"
#include "engine/parallel/pair_ranges.hpp"
#include "engine/physics/drift_kernel.hpp"
#include "engine/state/lees_edwards_box.hpp"
#include "engine/state/particle_store.hpp"
#include "engine/state/size_classes.hpp"

namespace densa::engine {

class Drift final : public ForceCompute::Opening {
 public:
  // Each thread's skin criterion and health (DriftResult).
  using ThreadResult = DriftResult;
  // needs_rebuild(max_disp2): whether the pair list must be rebuilt before the forces.
  // `results` holds at least one entry per thread of the team. `classes`: the store's masses and
  // moments of inertia per size class (ForceCompute::size_classes()).
  Drift(ParticleStore& particles, const PairRanges& ranges, const SizeClasses& classes,
        const LeesEdwardsBox& box, double dt, double shear_rate, std::vector<ThreadResult>& results,
        std::function<bool(double)> needs_rebuild);

  // Thread `thread` of `team` drifts the particles it finishes in the force pass (the pair
  // ranges' particles when they cover the store; otherwise equal parts).
  void run(int thread, int team) override;
  // The forces follow in the same region unless a position is not a number or the list needs a
  // rebuild (every thread reads the same results, so all give the same answer).
  bool proceed(int team) const override;
  // The team's results combined.
  ThreadResult combined(int team) const;
  static ThreadResult combined(const std::vector<ThreadResult>& results, int team);
  // The per-particle kernel, for store `particles` and the box at the drift's end.
  static DriftKernel kernel(ParticleStore& particles, const SizeClasses& classes,
                            const LeesEdwardsBox& box, double dt, double shear_rate);

 private:
  ParticleStore& p_;
  const PairRanges& ranges_;
  const DriftKernel kernel_;
  std::vector<ThreadResult>& results_;
  std::function<bool(double)> needs_rebuild_;
};

}  // namespace densa::engine
