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
#include "engine/state/packing.hpp"
#include "engine/state/time_step.hpp"

namespace densa::engine {

namespace {

// The checks of Simulation::validate, each an InputError naming the key (exit 2).
void positive(double v, const char* key) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw InputError(fmt::format("{} must be positive (got {})", key, v));
}
void non_negative(double v, const char* key) {
  if (!(v >= 0.0) || !std::isfinite(v))
    throw InputError(fmt::format("{} must be >= 0 (got {})", key, v));
}

// The system: size, packing fraction, radii, density and fractions.
void validate_system(const Parameters& p) {
  if (p.system.n <= 0)
    throw InputError(fmt::format("system.n must be positive (got {})", p.system.n));
  if (p.system.n > 100'000'000) throw InputError("system.n is larger than 1e8");
  if (!(p.system.phi > 0.0) || p.system.phi >= 0.74)
    throw InputError(fmt::format("system.phi must be in (0, 0.74) (got {})", p.system.phi));
  positive(p.system.radius_small, "system.radii[0]");
  positive(p.system.radius_large, "system.radii[1]");
  // Type 0 is the small sphere (docs/paraview.md, the fractions' order): [small, large].
  if (p.system.radius_small > p.system.radius_large)
    throw InputError(fmt::format(
        "system.radii = [{}, {}]: the radii are [small, large], the first (type 0) may not be "
        "larger than the second",
        p.system.radius_small, p.system.radius_large));
  positive(p.system.density, "system.density");
  if (!(p.system.fraction_small >= 0.0 && p.system.fraction_small <= 1.0))
    throw InputError("system.fractions must be in [0, 1]");
}

// The forces: the fluid, the contact and the lubrication.
void validate_forces(const Parameters& p) {
  positive(p.fluid.viscosity, "fluid.viscosity");
  positive(p.contact.kn, "contact.kn");
  non_negative(p.contact.kt, "contact.kt");
  non_negative(p.contact.friction, "contact.friction");
  positive(p.lubrication.h_cut, "lubrication.h_cut");
  positive(p.lubrication.h_min, "lubrication.h_min");
  // The shear resistance Y_A ~ ln(a'/h) is negative for gaps beyond a': a cutoff beyond 1 would
  // let those pairs put energy in (docs/model.md, "Forces").
  if (!(p.lubrication.h_cut <= 1.0))
    throw InputError(fmt::format(
        "lubrication.h_cut must be <= 1 (got {}): the shear resistance ~ ln(a'/h) is negative for "
        "gaps h > a'",
        p.lubrication.h_cut));
  if (p.lubrication.h_min >= p.lubrication.h_cut)
    throw InputError(
        fmt::format("lubrication.h_min must be smaller than lubrication.h_cut (got "
                    "{} and {})",
                    p.lubrication.h_min, p.lubrication.h_cut));
}

// The shear, the activity and the run's own keys.
void validate_motion(const Parameters& p) {
  non_negative(p.shear.rate, "shear.rate");
  non_negative(p.shear.strain, "shear.strain");
  if (!(p.active.fraction >= 0.0 && p.active.fraction <= 1.0))
    throw InputError("active.fraction must be in [0, 1]");
  non_negative(p.active.force, "active.force");
  positive(p.active.persistence, "active.persistence");
  non_negative(p.active.start_strain, "active.start_strain");
  if (p.active.phase != "random" && p.active.phase != "synchronous")
    throw InputError("active.phase must be \"random\" or \"synchronous\" (got \"" + p.active.phase +
                     "\")");
  if (p.active.clock != "fixed" && p.active.clock != "poisson")
    throw InputError("active.clock must be \"fixed\" or \"poisson\" (got \"" + p.active.clock +
                     "\")");
  if (p.active.clock == "poisson" && p.active.phase == "synchronous")
    throw InputError(
        "active.phase = \"synchronous\" is for active.clock = \"fixed\": the Poisson clock has "
        "no phases (every particle's first run starts at active.start_strain)");
  non_negative(p.run.dt, "run.dt");
  positive(p.run.skin, "run.skin");
  positive(p.run.max_overlap, "run.max_overlap");
  if (p.run.threads < 0) throw InputError("run.threads must be >= 0");
  if (p.run.sort_every < 0) throw InputError("run.sort_every must be >= 0");
  prefetch_mode_from(p.run.prefetch);  // InputError for anything but auto, on, off
}

// What the keys give together: the time step within its stability limit, a box larger than
// twice the interaction range, a step that moves no sphere by half a radius, a run that ends.
void validate_run(const Parameters& p) {
  if (p.run.dt > 0.0 && !p.run.force) {
    const double limit = stable_time_step_limit(p);
    if (p.run.dt > limit)
      throw InputError(fmt::format(
          "run.dt = {} is beyond the stability limit {:.3g} for these parameters (contact, "
          "lubrication and drag time scales); pass run.force = true (or --force) to run anyway",
          p.run.dt, limit));
  }
  const double L = box_length_for(p.system);
  const double a_max = std::max(p.system.radius_small, p.system.radius_large);
  const double reach = 2 * a_max + p.lubrication.h_cut * a_max + p.run.skin;
  if (2.0 * reach >= L)
    throw InputError(fmt::format(
        "system.n = {} is too small: the box side {:.3g} must exceed twice the interaction "
        "range {:.3g}",
        p.system.n, L, reach));
  // One step must move no sphere by half a radius, whether sheared (speed rate * L at the
  // top of the box) or active (terminal speed F_a / 6 pi eta a), and the run must end: absurd
  // values used to overflow positions (UB in the cell list) or the step count (docs/
  // reliability.md).
  const double dt = p.run.dt > 0.0 ? p.run.dt : default_time_step(p);
  const double a_min = std::min(p.system.radius_small, p.system.radius_large);
  const double active_speed =
      p.active.fraction > 0.0 ? p.active.force / stokes_drag_coefficient(p.fluid.viscosity, a_min)
                              : 0.0;
  if (!(std::max(p.shear.rate * L, active_speed) * dt < 0.5 * a_min))
    throw InputError(fmt::format(
        "shear.rate = {} or active.force = {} moves a sphere by more than half a radius per "
        "step (dt = {:.3g})",
        p.shear.rate, p.active.force, dt));
  const double steps = p.shear.strain / (p.shear.rate > 0.0 ? p.shear.rate * dt : dt);
  if (!(steps <= 1e12))
    throw InputError(
        fmt::format("shear.strain = {} takes {:.3g} steps (at most 1e12)", p.shear.strain, steps));
  // The run-and-tumble index floor((t - t_on) / tau_p + phase) is an int64
  // (engine/physics/activity.hpp): the run, from t = 0 to its end, may not lie 2^52 persistence
  // times from the activity's start (io/checkpoint.cpp checks a restored clock the same way).
  if (p.active.fraction > 0.0) {
    const Activity activity(p.active, 0, p.shear.rate);
    const double end = steps * dt;
    if (!activity.counts_tumbles_at(0.0) || !activity.counts_tumbles_at(end))
      throw InputError(fmt::format(
          "active.persistence = {} is too short for this run: it spans {:.3g} persistence times "
          "(at most 2^52 = 4.5e15)",
          p.active.persistence,
          std::max(std::abs(activity.runs_since_start(0.0)),
                   std::abs(activity.runs_since_start(end)))));
  }
}

}  // namespace

void Simulation::validate(const Parameters& p) {
  validate_system(p);
  validate_forces(p);
  validate_motion(p);
  validate_run(p);
}

Simulation::Simulation(const Parameters& p) : params_(p) {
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
  cutoff_ = PairCutoff{p.lubrication.enabled ? p.lubrication.h_cut : 0.0,
                       p.run.skin * std::min(p.system.radius_small, p.system.radius_large)};
  max_radius_ = std::max(p.system.radius_small, p.system.radius_large);
  refresh();
}

Simulation::Simulation(const Parameters& p, ParticleStore particles, double box_length)
    : params_(p), particles_(std::move(particles)), box_(box_length, p.shear.rate) {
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
  cutoff_ = PairCutoff{p.lubrication.enabled ? p.lubrication.h_cut : 0.0,
                       p.run.skin * std::min(p.system.radius_small, p.system.radius_large)};
  max_radius_ = 0.0;
  for (double a : particles_.radius) max_radius_ = std::max(max_radius_, a);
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
      params_.shear.rate * cutoff_.list_distance(max_radius_, max_radius_) * (time_ - build_time_);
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
  timers_.neighbor += omp_get_wtime() - t0;
}

void Simulation::check_health(const ForceStats& s) {
  if (s.finite && s.max_overlap <= params_.run.max_overlap) return;
  // Find the offending pair for the diagnostic (serial, only on failure): the largest overlap
  // from the positions, or the first non-finite pair record. A non-finite force that no record
  // explains (without the detail the pairs keep no records; the drag, activity or an external
  // force) is reported by the first particle that has one.
  const auto& pf = forces_.pair_forces();
  const auto& p = particles_;
  std::int64_t worst = -1;
  double worst_overlap = -1.0;
  bool bad_record = false;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    if (pf.state[k] == kPairApart) continue;
    const auto i = pairs_.first()[k], j = pairs_.second()[k];
    const double ai = p.radius[i], aj = p.radius[j];
    const double d = norm(box_.minimum_image(p.position[i], p.position[j]).r);
    const double ov = (ai + aj - d) / std::min(ai, aj);
    const Vec3& f = pf.sum[k].force;
    bad_record = pf.detail && !std::isfinite(f.x + f.y + f.z);
    if (bad_record || ov > worst_overlap) {
      worst_overlap = ov;
      worst = static_cast<std::int64_t>(k);
      if (bad_record) break;
    }
  }
  std::string pair = "none";
  if (worst >= 0) {
    const auto k = static_cast<std::size_t>(worst);
    const auto i = pairs_.first()[k], j = pairs_.second()[k];
    const Vec3 ri = p.position[i], rj = p.position[j];
    pair =
        fmt::format("particles {} and {} at ({:.6g}, {:.6g}, {:.6g}) and ({:.6g}, {:.6g}, {:.6g})",
                    p.id[i], p.id[j], ri.x, ri.y, ri.z, rj.x, rj.y, rj.z);
  }
  if (!s.finite && !bad_record) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 f = p.force[i], t = p.torque[i];
      if (std::isfinite(f.x + f.y + f.z + t.x + t.y + t.z)) continue;
      const Vec3 r = p.position[i];
      throw PhysicsError(fmt::format(
          "non-finite force at step {} (strain {:.6g}) on particle {} at ({:.6g}, {:.6g}, {:.6g})",
          step_, strain(), p.id[i], r.x, r.y, r.z));
    }
  }
  if (!s.finite)
    throw PhysicsError(fmt::format("non-finite force at step {} (strain {:.6g}); worst pair: {}",
                                   step_, strain(), pair));
  throw PhysicsError(fmt::format(
      "overlap explosion at step {} (strain {:.6g}): max overlap {:.4g} a' > run.max_overlap "
      "= {:.4g}; pair: {}. Reduce run.dt or check the stiffness, unless the suspension is "
      "jammed: at a fixed rate a jammed contact network is compressed until its overlaps reach "
      "this limit (then eta_r and max_overlap grow steadily with strain in thermo.csv).",
      step_, strain(), s.max_overlap, params_.run.max_overlap, pair));
}

void Simulation::throw_non_finite_motion() const {
  const ParticleStore& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 r = p.position[i], u = p.velocity[i];
    if (std::isfinite(r.x + r.y + r.z + u.x + u.y + u.z)) continue;
    throw PhysicsError(fmt::format(
        "non-finite motion at step {} (strain {:.6g}) after the drift: particle {} at ({:.6g}, "
        "{:.6g}, {:.6g}) with velocity ({:.6g}, {:.6g}, {:.6g}), mass {:.6g}",
        step_, strain(), p.id[i], r.x, r.y, r.z, u.x, u.y, u.z, p.mass[i]));
  }
  throw PhysicsError(fmt::format("non-finite motion at step {} after the drift", step_));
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
    next_box.set_strain(params_.shear.rate * (static_cast<double>(step_ + 1) * dt_));
    next_drift = Drift::kernel(p, forces_.size_classes(), next_box, dt_, params_.shear.rate);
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
    Drift drift(p, forces_.pair_ranges(), forces_.size_classes(), box_, dt_, params_.shear.rate,
                drift_result_, [this](double max_disp2) { return needs_rebuild(max_disp2); });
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
