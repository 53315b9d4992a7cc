#include "app/run_loop.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>

#include "app/steady_report.hpp"
#include "engine/errors.hpp"
#include "engine/thermo.hpp"
#include "io/config.hpp"
#include "io/frame_builder.hpp"
#include "io/summary.hpp"
#include "io/thermo_writer.hpp"
#include "io/vtk_writer.hpp"

namespace densa::app {

namespace fs = std::filesystem;
using engine::Parameters;

std::int64_t steps_per_interval(const Parameters& p, double dt, double every) {
  if (every <= 0.0) return 0;
  const double per_step = p.shear.rate > 0.0 ? p.shear.rate * dt : dt;
  return std::max<std::int64_t>(1, std::llround(every / per_step));
}

namespace {

void print_thermo_header(std::ostream& log) {
  log << fmt::format("{:>10} {:>10} {:>10} {:>10} {:>11} {:>8} {:>8} {:>10} {:>10}\n", "strain",
                     "eta_r", "eta_r_c", "eta_r_h", "pressure", "z", "mu", "theta_s", "max_ovl");
}

void print_thermo(std::ostream& log, const engine::ThermoSample& s) {
  const std::string line = fmt::format(
      "{:>10.4f} {:>10.4g} {:>10.4g} {:>10.4g} {:>11.4g} {:>8.3f} {:>8.4f} {:>10.4g} "
      "{:>10.3g}\n",
      s.strain, s.eta_r, s.eta_r_contact, s.eta_r_hydro, s.pressure, s.z, s.mu, s.theta_s,
      s.max_overlap);
  log << mark_undefined(line);
  log.flush();
}

void print_end_summary(std::ostream& log, const io::RunTimings& t, const nlohmann::json& summary) {
  const auto& k = t.kernels;
  const double total = std::max(t.loop_seconds, 1e-12);
  log << fmt::format("\nLoop time {:.3f} s on {} threads for {} steps with {} particles\n",
                     t.loop_seconds, t.threads, t.steps, t.particles);
  log << fmt::format("Performance: {:.4g} steps/s, {:.4g} particle-steps/s, {} neighbour builds\n",
                     static_cast<double>(t.steps) / total, t.particle_steps_per_second(),
                     t.neighbor_builds);
  log << fmt::format("Load imbalance of the pair pass between threads: {:.1f} %\n",
                     100.0 * t.load_imbalance);
  const engine::TeamWaits& w = t.team_waits;
  if (w.team_seconds > 0.0)
    log << fmt::format(
        "Threads waiting for one another: {:.1f} % of their time in the force pass (after the "
        "drift {:.1f} %, after the pair pass {:.1f} %, at its end {:.1f} %)\n",
        100.0 * w.share(), 100.0 * w.after_opening / w.team_seconds,
        100.0 * w.after_pairs / w.team_seconds, 100.0 * w.at_end / w.team_seconds);
  if (t.pair_shares.size() > 1)
    log << fmt::format("Pair list split between threads: {:.3f} (rebalanced {} times)\n",
                       fmt::join(t.pair_shares, " / "), t.pair_rebalances);
  log << fmt::format("Prefetch ({}): partners and particle fields {}, pair records {}\n",
                     t.prefetch, t.prefetch_partners ? "on" : "off",
                     t.prefetch_records ? "on" : "off");
  log << "Section  |   time (s) |  %total\n";
  const std::pair<const char*, double> rows[] = {
      {"Neigh", k.neighbor},  {"Pair", k.pair},     {"Reduce", k.reduce},
      {"Integ", k.integrate}, {"Output", k.output}, {"Other", std::max(0.0, total - k.total())}};
  for (const auto& [name, s] : rows)
    log << fmt::format("{:<8} | {:>10.4f} | {:>7.2f}\n", name, s, 100.0 * s / total);
  print_steady_state(log, summary);
  log.flush();
}

}  // namespace

int run_loop(RunContext& ctx) {
  std::ostream& log = ctx.log ? *ctx.log : std::cout;
  engine::Simulation& sim = *ctx.sim;
  const Parameters& p = sim.params();
  const fs::path thermo_file = ctx.dir / "thermo.csv";
  const fs::path ckpt = ctx.dir / "checkpoint.bin";

  io::ThermoWriter thermo = ctx.resumed ? io::ThermoWriter::resume(thermo_file, sim.strain())
                                        : io::ThermoWriter::create(thermo_file);
  std::vector<engine::ThermoSample> rows =
      ctx.resumed ? io::read_thermo(thermo_file) : std::vector<engine::ThermoSample>{};
  io::VtkSeriesWriter vtk(ctx.dir, p.output.vtk_lubrication_pairs);
  if (ctx.resumed) vtk.open_for_resume(sim.strain());
  if (!ctx.resumed) {
    io::write_text_file(ctx.dir / "config.toml", io::config_to_toml(p));
    ctx.state.correlation = engine::VelocityCorrelation(
        0.5 * sim.box().length(), static_cast<int>(p.analysis.correlation_bins));
  }

  const double dt = sim.dt();
  const double per_step = p.shear.rate > 0.0 ? p.shear.rate * dt : dt;
  const auto total_steps = static_cast<std::int64_t>(std::llround(p.shear.strain / per_step));
  const auto k_thermo = steps_per_interval(p, dt, p.output.thermo_every);
  const auto k_vtk = steps_per_interval(p, dt, p.output.vtk_every);
  const auto k_render = ctx.render ? steps_per_interval(p, dt, p.output.render_every) : 0;
  const auto k_ckpt = steps_per_interval(p, dt, p.output.checkpoint_every);
  const auto k_corr = steps_per_interval(p, dt, p.analysis.correlation_every);
  const double steady_from =
      p.analysis.steady_start >= 0.0 ? p.analysis.steady_start : 0.5 * p.shear.strain;

  auto due = [&](std::int64_t k) { return k > 0 && sim.step_count() % k == 0; };
  auto observe = [&](bool first) {
    const double t0 = omp_get_wtime();
    const bool final_step = sim.step_count() >= total_steps;
    if (first || due(k_thermo) || final_step) {
      if (!(ctx.resumed && first)) {
        const auto s = engine::compute_thermo(sim);
        thermo.write(s);
        rows.push_back(s);
        print_thermo(log, s);
      }
    }
    if (!first && due(k_corr) &&
        (p.shear.rate > 0.0 ? sim.strain() : sim.time()) >= steady_from - 1e-12)
      ctx.state.correlation.add_sample(sim.particles().position, engine::nonaffine_velocities(sim),
                                       sim.box());
    const bool want_vtk = (first && !ctx.resumed && k_vtk > 0) || (!first && due(k_vtk));
    const bool want_render = !first && (due(k_render) || (final_step && k_render > 0));
    if (want_vtk || want_render) {
      const io::Frame frame = io::make_frame(sim, p.output.vtk_lubrication_pairs);
      if (want_vtk) vtk.write(frame);
      if (want_render) {
        fs::create_directories(ctx.dir / "render");
        ctx.render(frame, p,
                   ctx.dir / "render" / fmt::format("chains_{:06d}.png", ctx.state.render_frames));
        ++ctx.state.render_frames;
      }
    }
    if (!first && (due(k_ckpt) || final_step)) {
      ctx.state.vtk_frames = vtk.frames_written();
      io::write_checkpoint(ckpt, sim, ctx.state);
    }
    sim.timers().output += omp_get_wtime() - t0;
  };

  log << fmt::format(
      "densa {}: N = {}, phi = {}, L = {:.6g}, dt = {:.4g}, {} steps to strain {}, "
      "{} threads\n",
      DENSA_VERSION, p.system.n, p.system.phi, sim.box().length(), dt,
      total_steps - sim.step_count(), p.shear.strain, ctx.threads);
  print_thermo_header(log);

  const engine::KernelTimers timers_before = sim.timers();
  const engine::TeamWaits waits_before = sim.forces().team_waits();
  const std::vector<engine::ThreadPhases> phases_before = sim.forces().thread_phases();
  const std::int64_t step_before = sim.step_count();
  const std::int64_t builds_before = sim.neighbor_builds();
  const double t_start = omp_get_wtime();
  std::string status = "completed";
  int code = 0;
  try {
    observe(true);
    while (sim.step_count() < total_steps) {
      // The steps up to the next one observe() reads, in one batch (Simulation::run_steps: each
      // step's particle pass opens the next); only a step whose stress or contact network is
      // read records the pair detail.
      const std::int64_t now = sim.step_count();
      std::int64_t next = total_steps;
      for (const std::int64_t k : {k_thermo, k_vtk, k_render, k_ckpt, k_corr})
        if (k > 0) next = std::min(next, (now / k + 1) * k);
      auto due_at = [&](std::int64_t k) { return k > 0 && next % k == 0; };
      sim.run_steps(next - now,
                    due_at(k_thermo) || due_at(k_vtk) || due_at(k_render) || next >= total_steps);
      observe(false);
    }
  } catch (const PhysicsError& e) {
    status = std::string("failed: ") + e.what();
    code = 3;
    const std::string diag = fmt::format("densa: run failed physically: {}\n", e.what());
    std::cerr << diag;
    io::write_text_file(ctx.dir / "failure.txt", diag);
    // The last periodic checkpoint stays as it is; the broken state goes next to it.
    try {
      io::write_checkpoint(ctx.dir / "checkpoint_failed.bin", sim, ctx.state);
    } catch (const std::exception&) {
    }
  }
  const double t_end = omp_get_wtime();

  io::RunTimings t;
  t.steps = sim.step_count() - step_before;
  t.loop_seconds = t_end - t_start;
  t.particles = static_cast<std::int64_t>(sim.particles().size());
  t.threads = ctx.threads;
  t.neighbor_builds = sim.neighbor_builds() - builds_before;
  t.load_imbalance = sim.forces().pair_load_imbalance();
  t.team_waits = sim.forces().team_waits().since(waits_before);
  t.thread_phases = io::thread_phases_json(sim.forces().thread_phases(), phases_before, t.threads);
  t.pair_shares = sim.forces().pair_shares();
  t.pair_rebalances = sim.forces().pair_rebalances();
  t.prefetch = p.run.prefetch;
  t.prefetch_partners = sim.forces().prefetched_partners();
  t.prefetch_records = sim.forces().prefetched_records();
  const auto& now = sim.timers();
  t.kernels.neighbor = now.neighbor - timers_before.neighbor;
  t.kernels.pair = now.pair - timers_before.pair;
  t.kernels.reduce = now.reduce - timers_before.reduce;
  t.kernels.integrate = now.integrate - timers_before.integrate;
  t.kernels.output = now.output - timers_before.output;
  const nlohmann::json summary = io::make_summary(p, rows, ctx.state.correlation, t, status);
  io::write_text_file(ctx.dir / "summary.json", summary.dump(2) + "\n");
  if (ctx.state.correlation.samples() > 0)
    io::write_velocity_correlation(ctx.dir / "velocity_correlation.csv", ctx.state.correlation);
  print_end_summary(log, t, summary);
  return code;
}

}  // namespace densa::app
