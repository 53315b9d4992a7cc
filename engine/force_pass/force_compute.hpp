// Evaluates every force of docs/model.md ("Forces") for the current positions and (half-step)
// velocities, in one parallel region:
// 1. pair pass, over pairs (thread r takes the r-th of PairRanges' contiguous ranges):
//    lubrication, contact + history. Each pair adds its force and torque, in pair order, to
//    per-particle sums; the particles that two ranges share (PairRanges: "cut"), and every
//    particle on a step that records the detail, get per-pair records in PairForces instead;
// 2. particle pass, over particles: each takes its sum (or sums its records in pair order, the
//    same order), then adds its one-body forces (Stokes drag, activity) and, when asked, takes
//    the closing half kick of velocity Verlet (u += dt/2 F/m, w += dt/2 T/I) while the sums are
//    still in registers.
// No atomics: the result is bitwise the same for any thread count, and with or without detail.
#pragma once

#include <cmath>
#include <cstdint>

#include "engine/force_pass/fused_drift.hpp"
#include "engine/force_pass/pair_forces.hpp"
#include "engine/force_pass/prefetch_policy.hpp"
#include "engine/neighbors/pair_list.hpp"
#include "engine/parallel/balance_window.hpp"
#include "engine/parallel/pair_ranges.hpp"
#include "engine/parallel/pass_timing.hpp"
#include "engine/parallel/spin_barrier.hpp"
#include "engine/parameters.hpp"
#include "engine/physics/activity.hpp"
#include "engine/physics/drift_kernel.hpp"
#include "engine/physics/pair_kernels.hpp"
#include "engine/state/lees_edwards_box.hpp"
#include "engine/state/particle_store.hpp"
#include "engine/state/size_classes.hpp"

namespace densa::engine {

struct ForceStats {
  double max_overlap = 0.0;  // max delta / a' over contacts
  bool finite = true;
};

class ForceCompute {
 public:
  ForceCompute() = default;
  explicit ForceCompute(const Parameters& p);

  // half_kick > 0: also u += half_kick F/m, w += half_kick T/I for every particle.
  // detail: also fill the detail arrays of PairForces (stress, contact network).
  ForceStats compute(ParticleStore& particles, PairList& pairs, const LeesEdwardsBox& box,
                     const Activity& activity, double time, double dt, double half_kick = 0.0,
                     bool detail = true);

  // What a step does on every thread before its force pass, inside the pass's parallel region,
  // so that a step opens one region, not two (libgomp's fork and join each end in a system call:
  // docs/performance.md, "Two threads"): run(thread, team) on each thread, a barrier, then
  // proceed(team) on each, which must give every thread the same answer (it reads what all
  // run() calls wrote); false skips the pass.
  class Opening {
   public:
    virtual void run(int thread, int team) = 0;
    virtual bool proceed(int team) const = 0;

   protected:
    ~Opening() = default;
  };
  // compute() after `opening`, in the same region. False when opening.proceed() said no: then
  // nothing was computed, and the caller computes the forces (compute()) once it is ready.
  // timing().opening_seconds(): the time to the end of the opening (and its barrier).
  bool compute_after(Opening& opening, ForceStats& stats, ParticleStore& particles, PairList& pairs,
                     const LeesEdwardsBox& box, const Activity& activity, double time, double dt,
                     double half_kick, bool detail);

  // Armed, the next evaluation that runs its particle pass also takes the following step's opening
  // half kick and drift, particle by particle (a particle whose force is not a number excepted).
  FusedDrift& fused_drift() { return fused_drift_; }

  const PairForces& pair_forces() const { return pair_forces_; }
  // The contact part of pair k's force at the last evaluation (k touching: state has
  // kPairContact), from the positions and the updated spring, exactly as the step applied it.
  ContactForce contact_forces(const ParticleStore& particles, const PairList& pairs,
                              const LeesEdwardsBox& box, std::size_t k) const;
  const ContactModel& contact_model() const { return contact_; }
  // The repulsion of pair k at the last evaluation (k in its range: state has kPairRepulsion),
  // from the positions, exactly as the step applied it; on i.
  Vec3 repulsion_force(const ParticleStore& particles, const PairList& pairs,
                       const LeesEdwardsBox& box, std::size_t k) const;
  const RepulsionModel& repulsion_model() const { return repulsion_; }
  // The store's size classes as of the last neighbour build (refreshed with the pair constants;
  // an InputError there when a class holds two radii, masses or moments of inertia).
  const SizeClasses& size_classes() const { return classes_; }
  // Refreshes the size classes and the pair constants if `pairs` was rebuilt since (every
  // evaluation does it first; a drift that reads the masses before one, too).
  void prepare(const ParticleStore& particles, const PairList& pairs);
  const LubricationModel& lubrication_model() const { return lubrication_; }
  bool lubrication_enabled() const { return lubrication_on_; }
  // What the pass prefetches, and what the last evaluation did.
  const PrefetchPolicy& prefetch() const { return prefetch_; }
  void set_prefetch(PrefetchMode mode) { prefetch_.set_mode(mode); }
  // The threads' split of the pair list at the last evaluation: their shares, how often those
  // were rebalanced, the particles whose pairs two threads share (PairRanges).
  const PairRanges& pair_ranges() const { return ranges_; }
  // Tests and benchmarks: start the following evaluations from these shares.
  void set_pair_shares(std::vector<double> shares) { ranges_.set_shares(std::move(shares)); }
  // The pass's clocks: load imbalance, team waits, thread phases, the passes' seconds.
  const PassTiming& timing() const { return timing_; }
  PassTiming& timing() { return timing_; }

  // The particle pass alone (engine/force_pass/particle_pass.cpp), as thread `me` of a team of
  // `team` runs it after the pair pass: for the benchmarks, after an evaluation of the same state
  // (which leaves the per-particle sums cleared, so that the forces are the one-body ones).
  // False when a force or torque is not a number.
  // next_drift: also the next step's opening half kick and drift (close_with), particle by
  // particle.
  bool particle_pass(ParticleStore& particles, const PairList& pairs, const LeesEdwardsBox& box,
                     const Activity& activity, double time, double half_kick, bool detail,
                     std::size_t me, std::size_t team, bool next_drift = false);

 private:
  ContactModel contact_;
  LubricationModel lubrication_;
  RepulsionModel repulsion_;
  bool lubrication_on_ = true;
  PrefetchPolicy prefetch_;
  double viscosity_ = 0.1;
  PairForces pair_forces_;
  PairRanges ranges_;
  // Per particle: the pair forces and torques per unit radius added in the pair pass (zero
  // between evaluations: the particle pass takes and clears them).
  std::vector<PairSum> particle_sum_;
  SizeClasses classes_;
  PairConstants constants_[2][2];  // by size class (type & 1) of i and j
  std::int64_t table_build_ = -1;
  void refresh_constants(const ParticleStore& particles);
  // ForceCompute::evaluate, step by step (engine/force_pass/force_compute.cpp).
  struct Evaluation;
  struct ThreadResult;
  bool evaluate(Opening* opening, ForceStats& stats, ParticleStore& particles, PairList& pairs,
                const LeesEdwardsBox& box, const Activity& activity, double time, double dt,
                double half_kick, bool detail);
  bool begin_evaluation(const Evaluation& e);
  int run_team(Evaluation& e);
  void thread_pass(Evaluation& e);
  bool run_opening(Evaluation& e, ThreadResult& mine);
  void run_pair_pass(Evaluation& e, ThreadResult& mine);
  void wait_for_team(double& waited);
  void end_evaluation(const Evaluation& e, ForceStats& stats, int team);
  // engine/force_pass/pair_pass.cpp
  template <bool kLubrication, bool kDetail, bool kRepulsion>
  void pair_pass(ParticleStore& particles, PairList& pairs, const LeesEdwardsBox& box, double dt,
                 double& max_overlap);
  BalanceWindow balance_window_;  // the pair pass's busy times, for ranges_.rebalance
  // Between the pair pass and the particle pass; each thread's largest overlap and health, one
  // cache line each, combined after the pass (no critical section: an uncontended one is cheap,
  // a contended one sleeps in the kernel).
  SpinBarrier barrier_;
  struct alignas(64) ThreadResult {
    double max_overlap = 0.0;
    bool finite = true;
    ThreadTimes times;
  };
  PassTiming timing_;
  FusedDrift fused_drift_;
  // The largest overlap over the first `team` threads' pair passes (after the barrier that ends
  // them, or after the region).
  double team_max_overlap(int team) const;
  std::vector<ThreadResult> thread_result_;
};

}  // namespace densa::engine
