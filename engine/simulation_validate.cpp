// Simulation::validate: the keys of docs/model.md one by one, then what they give together.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/errors.hpp"
#include "engine/parallel/prefetch.hpp"
#include "engine/physics/drag.hpp"
#include "engine/physics/repulsion.hpp"
#include "engine/simulation.hpp"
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
  if (p.contact.friction_model != "constant" && p.contact.friction_model != "critical_load")
    throw InputError("contact.friction_model must be \"constant\" or \"critical_load\" (got \"" +
                     p.contact.friction_model + "\")");
  if (p.contact.friction_model == "critical_load") {
    positive(p.contact.critical_load, "contact.critical_load");
  } else if (p.contact.critical_load != 0.0) {
    throw InputError(
        "contact.critical_load is the critical load model's: set contact.friction_model = "
        "\"critical_load\" with it");
  }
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
  non_negative(p.repulsion.force, "repulsion.force");
  positive(p.repulsion.length, "repulsion.length");
  positive(p.repulsion.cutoff, "repulsion.cutoff");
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
          "lubrication, drag and repulsion time scales); pass run.force = true (or --force) to run "
          "anyway",
          p.run.dt, limit));
  }
  const double L = box_length_for(p.system);
  const double a_max = std::max(p.system.radius_small, p.system.radius_large);
  const double reach = 2 * a_max +
                       std::max(p.lubrication.h_cut * a_max, repulsion_reach(repulsion_model(p))) +
                       p.run.skin;
  if (2.0 * reach >= L)
    throw InputError(fmt::format(
        "system.n = {} is too small: the box side {:.3g} must exceed twice the interaction "
        "range {:.3g}",
        p.system.n, L, reach));
  // One step must move no sphere by half a radius, whether sheared (speed rate * L at the
  // top of the box) or active (terminal speed F_a / 6 pi eta a), and the run must end: absurd
  // values would overflow positions (UB in the cell list) or the step count (docs/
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
  // times from the activity's start (io/checkpoint_validation.cpp checks a restored clock the same
  // way).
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

}  // namespace densa::engine
