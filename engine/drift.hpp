// The opening half kick and drift of velocity Verlet (SPEC §1 "Dynamics"), for every particle:
//   u += dt/2 F/m,  w += dt/2 T/I,  r += dt u  (wrapped through the Lees–Edwards box; m and I
//   of the particle's size class),
// and the non-affine displacement (u - rate y x) dt that the skin criterion adds up. It runs on
// each thread of the force pass's team before the pair pass (a ForceCompute::Opening), so that a
// step opens one parallel region (Simulation::step).
#pragma once

#include <functional>
#include <vector>

#include "engine/force_compute.hpp"
#include "engine/lees_edwards_box.hpp"
#include "engine/pair_ranges.hpp"
#include "engine/particle_store.hpp"
#include "engine/size_classes.hpp"

namespace densa::engine {

class Drift final : public ForceCompute::Opening {
 public:
  // Each thread's largest squared non-affine displacement since the list was built, and whether
  // its positions and velocities are all numbers: one cache line each.
  struct alignas(64) ThreadResult {
    double max_disp2 = 0.0;
    bool finite = true;
  };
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

 private:
  ParticleStore& p_;
  const PairRanges& ranges_;
  const SizeClasses& classes_;
  const LeesEdwardsBox box_;
  const double half_, dt_, rate_;
  std::vector<ThreadResult>& results_;
  std::function<bool(double)> needs_rebuild_;
};

}  // namespace densa::engine
