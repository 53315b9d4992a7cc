// The system and its time stepping: particle store, Lees–Edwards box, pair list, forces,
// activity. One step is velocity-Verlet with the velocity-dependent forces evaluated at the
// half-step velocities (docs/model.md, "Dynamics"):
//   u(n+1/2) = u(n) + dt/2 F(n)/m,         w(n+1/2) = w(n) + dt/2 T(n)/I
//   r(n+1)   = r(n) + dt u(n+1/2)           (wrapped through the Lees–Edwards box)
//   F(n+1)   = F(r(n+1), u(n+1/2), w(n+1/2), t(n+1))
//   u(n+1)   = u(n+1/2) + dt/2 F(n+1)/m,    w(n+1) = w(n+1/2) + dt/2 T(n+1)/I
// A drag-like force -c u is then integrated stably for c dt / m < 2.
#pragma once

#include <cstdint>

#include "engine/force_pass/drift.hpp"
#include "engine/force_pass/force_compute.hpp"
#include "engine/neighbors/pair_list.hpp"
#include "engine/parallel/kernel_timers.hpp"
#include "engine/parameters.hpp"
#include "engine/physics/activity.hpp"
#include "engine/state/lees_edwards_box.hpp"
#include "engine/state/particle_store.hpp"

namespace densa::engine {

class Simulation {
 public:
  // Builds the packing and the initial state (affine velocities, rotation with the fluid).
  // Throws InputError for impossible parameters (see validate()).
  explicit Simulation(const Parameters& p);
  // For tests and checkpoints: a simulation of the given particles (every field filled by the
  // caller) in a box of side box_length; call refresh() before stepping.
  Simulation(const Parameters& p, ParticleStore particles, double box_length);

  static void validate(const Parameters& p);  // InputError naming the key

  void step();
  // n steps. Inside the batch each step's particle pass also takes the next step's opening half
  // kick and drift, particle by particle (engine/physics/drift_kernel.hpp): one pass over the
  // particles and one barrier fewer per step, the same bits as n calls of step(). Only the state at
  // the end is one to read. run_steps(n) records the pair detail as set_pair_detail() says, on
  // every step; run_steps(n, detail_at_end) on none but the last, and there only if detail_at_end.
  // If a step fails (PhysicsError) with a non-finite force, the other particles have taken the
  // next step's drift; with too large an overlap, none has.
  void run_steps(std::int64_t n);
  void run_steps(std::int64_t n, bool detail_at_end);

  // Rebuild pair list (and possibly sort) now, then evaluate forces for the current state
  // (with the pair detail). It changes no state: the positions, velocities, spins and contact
  // springs stay as they are (the springs take no increment: no time passes).
  void refresh();

  // Whether the following steps record the per-pair detail (contact and lubrication parts,
  // |F_n|, |F_t|) that the stress, the contact network and the renderer read. On by default;
  // the run loop turns it on only for the steps it observes (docs/performance.md).
  void set_pair_detail(bool on) { pair_detail_ = on; }
  // Tests and benchmarks: the threads' shares of the pair list from the next step on (they are
  // rebalanced from there; the results do not depend on them, engine/parallel/pair_ranges.hpp).
  void set_pair_shares(std::vector<double> shares) { forces_.set_pair_shares(std::move(shares)); }
  // Start a new window for PassTiming::pair_load_imbalance().
  void reset_load_balance() { forces_.timing().reset_load_balance(); }

  double time() const { return time_; }
  // The accumulated strain: gamma_0 + rate (t - t_0), with (t_0, gamma_0) the time and strain of
  // the last change of the rate (0, 0 while the rate has not changed: rate t).
  double strain() const { return strain_at(time_); }
  // The shear rate of the following steps: shear.rate, until set_shear_rate changes it.
  double shear_rate() const { return rate_; }
  // From the next step on, shear at `rate`: the strain goes on from where it is, and the
  // Lees-Edwards images, the affine flow of the drag and lubrication, the drift and every
  // rate-based observable follow. Between batches of steps (not inside run_steps). A checkpoint
  // (io/checkpoint.hpp) holds the configured shear.rate only, so a run whose rate was changed
  // does not resume as it ran.
  void set_shear_rate(double rate);
  std::int64_t step_count() const { return step_; }
  double dt() const { return dt_; }

  const Parameters& params() const { return params_; }
  ParticleStore& particles() { return particles_; }
  const ParticleStore& particles() const { return particles_; }
  const LeesEdwardsBox& box() const { return box_; }
  PairList& pairs() { return pairs_; }
  const PairList& pairs() const { return pairs_; }
  const ForceCompute& forces() const { return forces_; }
  const Activity& activity() const { return activity_; }
  const ForceStats& last_force_stats() const { return last_stats_; }
  KernelTimers& timers() { return timers_; }
  const KernelTimers& timers() const { return timers_; }
  std::int64_t neighbor_builds() const { return pairs_.builds(); }

  // A resumed run may change only its length, thread count, prefetch and outputs.
  void set_target_params(const Parameters& p) {
    params_.shear.strain = p.shear.strain;
    params_.run.threads = p.run.threads;
    set_prefetch(prefetch_mode_from(p.run.prefetch));
    params_.output = p.output;
  }
  // run.prefetch for the following steps (the same results whatever the mode).
  void set_prefetch(PrefetchMode mode) {
    params_.run.prefetch = prefetch_mode_name(mode);
    forces_.set_prefetch(mode);
  }
  // Restore the clock (checkpoints): time, step and the Lees–Edwards offset follow.
  void set_clock(double time, std::int64_t step);
  // Time since the last neighbour build (for the skin criterion); saved in checkpoints.
  double time_since_build() const { return time_ - build_time_; }
  void set_build_time(double t) { build_time_ = t; }

 private:
  // Forces for the current state, into the store and the timers; half_kick > 0 also applies
  // u += half_kick F/m, w += half_kick T/I (the closing half kick of a step); detail: fill the
  // per-pair detail arrays (engine/force_pass/pair_forces.hpp); spring_dt: the time over which the
  // contact springs grow by the tangential surface velocity (dt, or 0 for refresh()).
  void evaluate_forces(double half_kick, bool detail, double spring_dt);
  // The force pass's pair and particle seconds since the last call, into timers_.
  void add_pass_seconds();
  // One step; fuse_next: its particle pass also opens the next step (run_steps).
  void advance(bool fuse_next);
  // n steps, the pair detail on the inner ones and the last as given (run_steps).
  void run_batch(std::int64_t n, bool detail_inside, bool detail_at_end);
  // The activity's mean direction at time_ (Activity::mean_direction), before its forces.
  void set_mean_active_direction();
  void check_health(const ForceStats& s);
  // A position or velocity that is not a number after the drift: names the particle.
  [[noreturn]] void throw_non_finite_motion() const;
  bool needs_rebuild(double max_displacement2) const;
  double strain_at(double t) const { return strain_origin_ + rate_ * (t - time_origin_); }
  void rebuild_neighbors();
  void spatial_sort();

  Parameters params_;
  ParticleStore particles_;
  LeesEdwardsBox box_;
  PairList pairs_;
  PairCutoff cutoff_;
  ForceCompute forces_;
  Activity activity_;
  ForceStats last_stats_;
  // Each thread's part of the drift's skin criterion and health (engine/force_pass/drift.hpp).
  std::vector<Drift::ThreadResult> drift_result_;
  // The last step's particle pass took this step's opening half kick and drift (run_steps), on
  // drift_team_ threads, whose results are in drift_result_.
  bool drift_taken_ = false;
  int drift_team_ = 1;
  KernelTimers timers_;
  double dt_ = 0.0;
  double time_ = 0.0;
  double build_time_ = 0.0;
  double rate_ = 0.0;           // the shear rate of the steps
  double strain_origin_ = 0.0;  // the strain at time_origin_, the last change of the rate
  double time_origin_ = 0.0;
  double build_rate_bound_ = 0.0;  // the largest rate since the last neighbour build
  double max_radius_ = 0.0;
  std::int64_t step_ = 0;
  bool pair_detail_ = true;
};

}  // namespace densa::engine
