#include "io/checkpoint_validation.hpp"

#include <fmt/format.h>

#include <cmath>

#include "engine/errors.hpp"
#include "engine/simulation.hpp"
#include "engine/state/packing.hpp"

namespace densa::io {

namespace {

bool finite(const engine::Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

void check_restored_timings(const CheckpointReader& r, const TimingTotals& t) {
  constexpr std::int64_t kMax = std::int64_t{1} << 62;
  for (const std::int64_t v : {t.processes, t.steps, t.neighbor_builds})
    if (v < 0 || v > kMax) r.corrupt("timings out of range");
  for (const double v : {t.loop_seconds, t.kernels.neighbor, t.kernels.pair, t.kernels.reduce,
                         t.kernels.integrate, t.kernels.output, t.team_waits.after_opening,
                         t.team_waits.after_pairs, t.team_waits.at_end, t.team_waits.team_seconds})
    if (!(v >= 0.0 && std::isfinite(v))) r.corrupt("timings out of range");
}

void check_restored_clock(const CheckpointReader& r, const engine::Parameters& prm,
                          const RestoredClock& clock, const RunState& state) {
  const double time = clock.time, dt = clock.dt;
  const std::int64_t step = clock.step, builds = clock.builds;
  if (!(clock.length > 0.0) || !(dt > 0.0) || step < 0) r.corrupt("clock or box out of range");
  // Counters the run goes on incrementing: one near the int64 limit would overflow (the
  // fuzzer's neighbour build count of 2^63 - 1). 2^62 is more than any run reaches (runs are
  // limited to 10^12 steps: Simulation::validate).
  constexpr std::int64_t kCounterMax = std::int64_t{1} << 62;
  if (step > kCounterMax) r.corrupt("step count out of range");
  if (builds < 0 || builds > kCounterMax) r.corrupt("neighbour build count out of range");
  if (state.vtk_frames < 0 || state.vtk_frames > kCounterMax || state.render_frames < 0 ||
      state.render_frames > kCounterMax)
    r.corrupt("frame counters out of range");
  if (!std::isfinite(time) || !(clock.build_time >= 0.0 && clock.build_time <= time) ||
      state.correlation.samples() < 0)
    r.corrupt("clock or box out of range");
  // The engine's clock is t = step dt (Simulation::advance): a restored time that is not would
  // jump at the next step, past the run-and-tumble clocks checked at `time` (the fuzzer's
  // Poisson clock that then added up 2^52 runs in one step).
  if (time != static_cast<double>(step) * dt) r.corrupt("time is not step count x time step");
  // The run-and-tumble index floor((time - start) / tau_p + phase) is an int64
  // (engine/physics/activity.hpp): a clock that many persistence times from the activity's start is
  // not a run's (the fuzzer's 1.25e19 tumbles).
  const engine::Activity activity(prm.active, 0, prm.shear.rate);
  const double next = (static_cast<double>(step) + 1.0) * dt;  // the next step's clock
  if (!activity.counts_tumbles_at(time) || !activity.counts_tumbles_at(next))
    r.corrupt("clock out of range for active.persistence and active.start_strain");
}

void check_restored_state(const CheckpointReader& r, const engine::Parameters& prm,
                          const engine::ParticleStore& p, double length, double dt) {
  try {
    engine::Simulation::validate(prm);
  } catch (const InputError& e) {
    r.corrupt(fmt::format("embedded config: {}", e.what()));
  }
  const double expected = engine::box_length_for(prm.system);
  if (!(std::abs(length - expected) <= 1e-9 * expected)) r.corrupt("box length does not match");
  if (!std::isfinite(dt)) r.corrupt("time step out of range");
  const std::size_t n = p.size();
  std::vector<bool> seen(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const engine::Vec3& x = p.position[i];
    if (!(x.x >= 0.0 && x.x < length && x.y >= 0.0 && x.y < length && x.z >= 0.0 && x.z < length))
      r.corrupt(fmt::format("particle {} is outside the box", i));
    if (!finite(p.velocity[i]) || !finite(p.omega[i]) || !finite(p.force[i]) ||
        !finite(p.torque[i]) || !finite(p.displacement[i]) || !finite(p.external_force[i]))
      r.corrupt(fmt::format("particle {} has a non-finite velocity, force or displacement", i));
    if (p.radius[i] != prm.system.radius_small && p.radius[i] != prm.system.radius_large)
      r.corrupt(fmt::format("particle {} has a radius the config does not have", i));
    if (!(p.mass[i] > 0.0 && std::isfinite(p.mass[i]) && p.inertia[i] > 0.0 &&
          std::isfinite(p.inertia[i])))
      r.corrupt(fmt::format("particle {} has a non-positive mass or inertia", i));
    // Mass and inertia follow from the radius and the config's density (m = 4/3 pi rho a^3,
    // I = 2/5 m a^2): a file that says otherwise is not this run's.
    const double a = p.radius[i];
    const double m = engine::sphere_mass(prm.system.density, a);
    const double inertia = engine::sphere_inertia(m, a);
    if (!(std::abs(p.mass[i] - m) <= 1e-12 * m &&
          std::abs(p.inertia[i] - inertia) <= 1e-12 * inertia))
      r.corrupt(
          fmt::format("particle {} has a mass or inertia its radius and system.density do "
                      "not give",
                      i));
    // The next step must not carry it across more than half the box.
    const double reach = dt * (norm(p.velocity[i]) +
                               dt * (norm(p.force[i]) + norm(p.external_force[i])) / p.mass[i]);
    if (!(reach < 0.5 * length)) r.corrupt(fmt::format("particle {} moves too fast", i));
    const std::int64_t id = p.id[i];
    if (id < 0 || static_cast<std::uint64_t>(id) >= n || seen[static_cast<std::size_t>(id)])
      r.corrupt("particle ids are not a permutation of 0..n-1");
    seen[static_cast<std::size_t>(id)] = true;
    if ((p.type[i] != 0 && p.type[i] != 1) || p.active[i] > 1)
      r.corrupt(fmt::format("particle {} has an unknown type or activity flag", i));
  }
}

void check_restored_runs(const CheckpointReader& r, const engine::Activity& activity,
                         const engine::ParticleStore& p, const std::vector<std::int64_t>& run_index,
                         const std::vector<double>& run_end, double time) {
  constexpr auto kRunMax = static_cast<std::int64_t>(0x1p52);
  auto count = [](double c) { return std::abs(c) <= 0x1p52 && std::nearbyint(c) == c; };
  const double runs = activity.runs_since_start(time);
  // A Poisson clock adds up its runs from its last one: it must not be far behind (or, for an
  // active particle once the activity is on, have none), else the next step would add up to
  // 2^52 of them.
  const bool poisson_on = activity.poisson() && activity.on_at(time);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const engine::PeriodicImage& m = p.image[i];
    if (!count(m.x) || !count(m.y) || !count(m.z))
      r.corrupt(fmt::format("particle {} has an image count out of range", i));
    if (!finite(p.nonaffine_before_build[i]) || !finite(p.run_origin[i]))
      r.corrupt(fmt::format("particle {} has a non-finite displacement or run origin", i));
    const std::int64_t k = run_index[i];
    if (k == engine::TumbleClock::kNoRun) {
      if (poisson_on && p.active[i])
        r.corrupt(fmt::format("active particle {} has no run-and-tumble clock", i));
      continue;
    }
    if (k < -kRunMax || k > kRunMax || !std::isfinite(run_end[i]) ||
        (activity.poisson() && (k < 0 || !(run_end[i] > runs - 1.0))))
      r.corrupt(fmt::format("particle {} has a run-and-tumble clock out of range", i));
  }
}

}  // namespace densa::io
