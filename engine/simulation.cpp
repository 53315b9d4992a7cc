#include "engine/simulation.hpp"
#include "engine/parallel/parallel.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "engine/errors.hpp"
#include "engine/force_pass/drift.hpp"
#include "engine/parallel/prefetch.hpp"
#include "engine/physics/drag.hpp"
#include "engine/physics/drift_kernel.hpp"
#include "engine/physics/repulsion.hpp"
#include "engine/state/packing.hpp"
#include "engine/state/time_step.hpp"

namespace densa::engine {

namespace {

// The pair list's reach: lubrication's h_cut a' (when on) or the repulsion's h_R (when on),
// and the skin.
PairCutoff pair_cutoff(const Parameters& p) {
  return PairCutoff{p.lubrication.enabled ? p.lubrication.h_cut : 0.0,
                    p.run.skin * std::min(p.system.radius_small, p.system.radius_large),
                    repulsion_reach(repulsion_model(p))};
}

}  // namespace

Simulation::Simulation(const Parameters& p)
    : params_(p), rate_(p.shear.rate), build_rate_bound_(p.shear.rate) {
  validate(p);
  const PackingResult pack = make_packing(p.system, particles_);
  box_ = LeesEdwardsBox(pack.box_length, p.shear.rate);
  // Start moving with the fluid: u = U(r), w = Omega.
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    particles_.velocity[i] = box_.flow_velocity(particles_.position[i]);
    particles_.omega[i] = box_.flow_vorticity();
  }
  activity_ = Activity(p.active, static_cast<std::uint64_t>(p.system.seed), p.shear.rate);
  const auto active = activity_.choose_active(particles_.size());
  for (std::size_t i = 0; i < particles_.size(); ++i)
    particles_.active[i] = active[static_cast<std::size_t>(particles_.id[i])];
  dt_ = p.run.dt > 0.0 ? p.run.dt : default_time_step(p);
  forces_ = ForceCompute(p);
  cutoff_ = pair_cutoff(p);
  max_radius_ = std::max(p.system.radius_small, p.system.radius_large);
  refresh();
}

Simulation::Simulation(const Parameters& p, ParticleStore particles, double box_length)
    : params_(p),
      particles_(std::move(particles)),
      box_(box_length, p.shear.rate),
      rate_(p.shear.rate),
      build_rate_bound_(p.shear.rate) {
  activity_ = Activity(p.active, static_cast<std::uint64_t>(p.system.seed), p.shear.rate);
  // A store filled field by field (tests) may leave out the unwrapping and the clocks: none
  // counted yet (the unwrapped positions start at the positions), fresh clocks filled on use.
  const std::size_t n = particles_.size();
  if (particles_.tumble.size() != n) particles_.tumble.assign(n, TumbleClock{});
  if (particles_.run_origin.size() != n) particles_.run_origin.assign(n, Vec3{});
  if (particles_.image.size() != n) particles_.image.assign(n, PeriodicImage{});
  if (particles_.nonaffine_before_build.size() != n)
    particles_.nonaffine_before_build.assign(n, Vec3{});
  dt_ = p.run.dt > 0.0 ? p.run.dt : default_time_step(p);
  forces_ = ForceCompute(p);
  cutoff_ = pair_cutoff(p);
  max_radius_ = 0.0;
  for (double a : particles_.radius) max_radius_ = std::max(max_radius_, a);
}

void Simulation::set_shear_rate(double rate) {
  strain_origin_ = strain();
  time_origin_ = time_;
  rate_ = rate;
  box_.set_shear_rate(rate);
  build_rate_bound_ = std::max(build_rate_bound_, rate);
}

void Simulation::set_clock(double time, std::int64_t step) {
  time_ = time;
  step_ = step;
  box_.set_strain(strain());
}

void Simulation::refresh() {
  rebuild_neighbors();
  // The forces of the state as it is. No time passes, so the springs take no increment
  // (dt = 0). The pass still puts each spring back into its tangent plane and under its Coulomb
  // limit (contact_force), which for a spring a step left changes at most its last bits: the
  // springs are restored after it, so that refreshing leaves the state unchanged, however often.
  set_mean_active_direction();
  const std::vector<Vec3> springs = pairs_.history();
  evaluate_forces(0.0, true, 0.0);
  pairs_.history() = springs;
}

void Simulation::set_mean_active_direction() {
  Vec3 mean{};
  if (activity_.zero_net_force() && activity_.on_at(time_)) {
    // Serial, in store order: the same sum for any thread count. The directions depend on the
    // time alone, so the drift may come before or after.
    const ParticleStore& p = particles_;
    const double runs = activity_.runs_since_start(time_);
    std::size_t count = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.active[i]) continue;
      mean += activity_.direction_at(p.id[i], runs, p.tumble[i]);
      ++count;
    }
    if (count > 0) mean *= 1.0 / static_cast<double>(count);
  }
  activity_.set_mean_direction(mean);
}

void Simulation::evaluate_forces(double half_kick, bool detail, double spring_dt) {
  last_stats_ =
      forces_.compute(particles_, pairs_, box_, activity_, time_, spring_dt, half_kick, detail);
  add_pass_seconds();
}

void Simulation::add_pass_seconds() {
  const PassSeconds s = forces_.timing().take_seconds();
  timers_.pair += s.pair;
  timers_.reduce += s.reduce;
}

bool Simulation::needs_rebuild(double m2) const {
  // A pair separation changes by the non-affine displacements of both particles plus the
  // affine part rate * r_y * t (|r_y| below the list distance): rebuild before the sum can
  // exceed the skin. m2 = max |non-affine displacement|^2 since the last build.
  const double affine =
      build_rate_bound_ * cutoff_.list_distance(max_radius_, max_radius_) * (time_ - build_time_);
  return 2.0 * std::sqrt(m2) + affine > cutoff_.skin;
}

void Simulation::spatial_sort() {
  // Order particles by cell (x-major), so that pairs and particles near in space are near in
  // memory. Deterministic: a stable sort by cell index. (A Z-order curve was measured slower:
  // 2.3e6 against 3.2e6 particle-steps/s at N = 10^6 — docs/performance.md.)
  CellList cells;
  cells.build(particles_.position, box_, cutoff_.list_distance(max_radius_, max_radius_));
  const auto& order = cells.sorted();
  particles_.permute(order);
  pairs_.remap(order);
}

void Simulation::rebuild_neighbors() {
  const double t0 = omp_get_wtime();
  const auto builds = pairs_.builds();
  if (params_.run.sort_every > 0 && builds % params_.run.sort_every == 0) spatial_sort();
  pairs_.build(particles_, box_, cutoff_, max_radius_);
  // The non-affine displacement since the last build joins the run's.
  Vec3* displacement = particles_.displacement.data();
  Vec3* before_build = particles_.nonaffine_before_build.data();
#pragma omp parallel for schedule(static) if (opens_team(particles_.size()))
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    before_build[i] += displacement[i];
    displacement[i] = Vec3{};
  }
  build_time_ = time_;
  build_rate_bound_ = rate_;
  timers_.neighbor += omp_get_wtime() - t0;
}

void Simulation::step() { advance(false); }

void Simulation::run_steps(std::int64_t n) { run_batch(n, pair_detail_, pair_detail_); }

void Simulation::run_steps(std::int64_t n, bool detail_at_end) {
  run_batch(n, false, detail_at_end);
}

void Simulation::run_batch(std::int64_t n, bool detail_inside, bool detail_at_end) {
  const bool detail = pair_detail_;
  for (std::int64_t k = 0; k < n; ++k) {
    const bool last = k + 1 == n;
    pair_detail_ = last ? detail_at_end : detail_inside;
    advance(!last);
  }
  pair_detail_ = detail;
}

void Simulation::advance(bool fuse_next) {
  ParticleStore& p = particles_;
  // Next clock first: the box offset at t(n+1) is used by wrap() and the forces.
  ++step_;
  time_ = static_cast<double>(step_) * dt_;
  box_.set_strain(strain());
  set_mean_active_direction();
  const auto threads = static_cast<std::size_t>(omp_get_max_threads());
  if (drift_result_.size() < threads) drift_result_.resize(threads);

  // Within a batch, the particle pass also opens the next step: its drift ends at that step's
  // time, t(n+2), as that step would compute it. Armed right before each force evaluation, after
  // any rebuild (a spatial sort moves the store's arrays).
  DriftKernel next_drift;
  auto open_next_step = [&] {
    if (!fuse_next) return;
    forces_.prepare(p, pairs_);  // the masses, for a store just restored
    LeesEdwardsBox next_box = box_;
    next_box.set_strain(strain_at(static_cast<double>(step_ + 1) * dt_));
    next_drift = Drift::kernel(p, forces_.size_classes(), next_box, dt_, rate_);
    forces_.fused_drift().arm(&next_drift, drift_result_.data(), params_.run.max_overlap);
  };
  // Whatever happens in this step, the force pass does not keep a pointer to next_drift.
  struct Disarm {
    ForceCompute& forces;
    ~Disarm() { forces.fused_drift().disarm(); }
  } disarm{forces_};
  const double half = 0.5 * dt_;
  if (drift_taken_) {
    // The opening half kick and drift were taken by the last step's particle pass.
    drift_taken_ = false;
    const Drift::ThreadResult all = Drift::combined(drift_result_, drift_team_);
    if (!all.finite) throw_non_finite_motion();
    if (needs_rebuild(all.max_disp2)) rebuild_neighbors();
    open_next_step();
    evaluate_forces(half, pair_detail_, dt_);
  } else {
    // Opening half kick and drift of velocity Verlet (docs/model.md, "Dynamics"):
    // u += dt/2 F/m, w += dt/2 T/I, r += dt u. Run by the force pass's threads in its parallel
    // region, before the pair pass (engine/force_pass/drift.hpp): one region per step.
    forces_.prepare(p, pairs_);  // the masses, for a store just restored
    Drift drift(p, forces_.pair_ranges(), forces_.size_classes(), box_, dt_, rate_, drift_result_,
                [this](double max_disp2) { return needs_rebuild(max_disp2); });
    // Forces at t(n+1) and, in the same pass, the closing half kick u += dt/2 F/m.
    open_next_step();
    const bool done = forces_.compute_after(drift, last_stats_, p, pairs_, box_, activity_, time_,
                                            dt_, half, pair_detail_);
    timers_.integrate += forces_.timing().opening_seconds();
    if (done) {
      add_pass_seconds();
    } else {
      const Drift::ThreadResult all = drift.combined(forces_.timing().opening_team());
      // Nothing downstream (images, cells, pairs) is defined for a position that is not a
      // number. (A spin that is not a number goes into the pair forces, whose health check
      // names the pair.)
      if (!all.finite) throw_non_finite_motion();
      rebuild_neighbors();
      open_next_step();
      evaluate_forces(half, pair_detail_, dt_);
    }
  }
  // The particle pass took the next step's drift, unless the step fails its health check
  // (FusedDrift): then the state the diagnostic reads is this step's.
  if (fuse_next && forces_.fused_drift().taken()) {
    drift_taken_ = true;
    drift_team_ = forces_.fused_drift().team();
  }
  check_health(last_stats_);
}

}  // namespace densa::engine
