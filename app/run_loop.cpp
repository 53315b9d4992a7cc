#include "app/run_loop.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>

#include "app/progress.hpp"
#include "app/steady_report.hpp"
#include "app/stop_signal.hpp"
#include "engine/errors.hpp"
#include "engine/observables/thermo.hpp"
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
  log << fmt::format("{:>10} {:>10} {:>10} {:>10} {:>10} {:>11} {:>8} {:>8} {:>10} {:>10}\n",
                     "step", "strain", "eta_r", "eta_r_c", "eta_r_h", "pressure", "z", "mu",
                     "theta_s", "max_ovl");
}

void print_thermo(std::ostream& log, const engine::ThermoSample& s) {
  const std::string line = fmt::format(
      "{:>10} {:>10.4f} {:>10.4g} {:>10.4g} {:>10.4g} {:>11.4g} {:>8.3f} {:>8.4f} {:>10.4g} "
      "{:>10.3g}\n",
      s.step, s.strain, s.eta_r, s.eta_r_contact, s.eta_r_hydro, s.pressure, s.z, s.mu, s.theta_s,
      s.max_overlap);
  log << mark_undefined(line);
  log.flush();
}

void print_end_summary(std::ostream& log, const io::RunTimings& t, const nlohmann::json& summary) {
  const auto& k = t.kernels;
  const double total = std::max(t.loop_seconds, 1e-12);
  log << fmt::format("\nLoop time {:.3f} s on {} threads for {} steps with {} particles\n",
                     t.loop_seconds, t.threads, t.steps, t.particles);
  if (t.earlier.processes > 0) {
    const io::TimingTotals all = t.totals();
    log << fmt::format("The whole run, over {} processes: {} steps in {:.3f} s\n", all.processes,
                       all.steps, all.loop_seconds);
  }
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
  log << "(Integ: the drift of each batch's first step only; the particle pass takes every other "
         "step's drift, counted in Reduce)\n";
  print_steady_state(log, summary);
  log.flush();
}

// The batch after one of `steps` steps that took `seconds`: about a quarter of a second of
// steps, growing at most fourfold from one batch to the next.
std::int64_t next_batch(std::int64_t steps, double seconds) {
  constexpr double kBatchSeconds = 0.25;
  const double target = seconds > 0.0 ? static_cast<double>(steps) * kBatchSeconds / seconds
                                      : 4.0 * static_cast<double>(steps);
  return std::clamp<std::int64_t>(std::llround(std::min(target, 1e12)), 1, 4 * steps);
}

// c(r) of a resumed run over its own window: when the window's start has moved past samples the
// checkpoint holds (a resume to a longer run), the sum is rebuilt from the samples left, in
// their order, as a run of that length would have added them.
void keep_window_samples(io::RunState& state, double window_start) {
  auto& samples = state.correlation_samples;
  if (samples.size() != static_cast<std::size_t>(state.correlation.samples())) return;
  const auto first_kept = std::find_if(samples.begin(), samples.end(), [&](const auto& s) {
    return s.strain >= window_start - 1e-12;
  });
  if (first_kept == samples.begin()) return;
  samples.erase(samples.begin(), first_kept);
  engine::VelocityCorrelation sum(state.correlation.r_max(), state.correlation.bins());
  for (const auto& s : samples) sum.add(s.c);
  state.correlation = std::move(sum);
}

}  // namespace

int run_loop(RunContext& ctx) {
  RunLog& log = *ctx.log;
  std::ostream& out = log.out();
  engine::Simulation& sim = *ctx.sim;
  const Parameters& p = sim.params();
  const fs::path thermo_file = ctx.dir / "thermo.csv";
  const fs::path ckpt = io::checkpoint_file(ctx.dir);
  const fs::path ckpt_prev = io::previous_checkpoint_file(ctx.dir);

  io::ThermoWriter thermo = ctx.resumed ? io::ThermoWriter::resume(thermo_file, sim.step_count())
                                        : io::ThermoWriter::create(thermo_file);
  std::vector<engine::ThermoSample> rows =
      ctx.resumed ? io::read_thermo(thermo_file) : std::vector<engine::ThermoSample>{};
  io::VtkSeriesWriter vtk(ctx.dir, p.output.vtk_lubrication_pairs);
  if (ctx.resumed) vtk.open_for_resume(sim.strain());
  io::write_text_file(ctx.dir / "config.toml", io::config_to_toml(ctx.config));
  if (!ctx.resumed)
    ctx.state.correlation = engine::VelocityCorrelation(
        0.5 * sim.box().length(), static_cast<int>(p.analysis.correlation_bins));

  const double dt = sim.dt();
  const double per_step = p.shear.rate > 0.0 ? p.shear.rate * dt : dt;
  const auto total_steps = static_cast<std::int64_t>(std::llround(p.shear.strain / per_step));
  const auto k_thermo = steps_per_interval(p, dt, p.output.thermo_every);
  const auto k_vtk = steps_per_interval(p, dt, p.output.vtk_every);
  const auto k_render = ctx.render ? steps_per_interval(p, dt, p.output.render_every) : 0;
  const auto k_ckpt = steps_per_interval(p, dt, p.output.checkpoint_every);
  const auto k_corr = steps_per_interval(p, dt, p.analysis.correlation_every);
  const bool window_moves = p.analysis.steady_start < 0.0;
  const double steady_from = window_moves ? 0.5 * p.shear.strain : p.analysis.steady_start;
  if (ctx.resumed) keep_window_samples(ctx.state, steady_from);

  const engine::KernelTimers timers_before = sim.timers();
  const engine::TeamWaits waits_before = sim.forces().timing().team_waits();
  const std::vector<engine::ThreadPhases> phases_before = sim.forces().timing().thread_phases();
  const std::int64_t step_before = sim.step_count();
  const std::int64_t builds_before = sim.neighbor_builds();
  double t_start = omp_get_wtime();

  // This process's timings so far, with the earlier processes' (ctx.state.timings) beside them.
  auto timings_now = [&]() {
    io::RunTimings t;
    t.steps = sim.step_count() - step_before;
    t.loop_seconds = omp_get_wtime() - t_start;
    t.particles = static_cast<std::int64_t>(sim.particles().size());
    t.threads = ctx.threads;
    t.neighbor_builds = sim.neighbor_builds() - builds_before;
    t.load_imbalance = sim.forces().timing().pair_load_imbalance();
    t.team_waits = sim.forces().timing().team_waits().since(waits_before);
    t.thread_phases =
        io::thread_phases_json(sim.forces().timing().thread_phases(), phases_before, t.threads);
    t.pair_shares = sim.forces().pair_ranges().shares();
    t.pair_rebalances = sim.forces().pair_ranges().rebalances();
    t.prefetch = p.run.prefetch;
    t.prefetch_partners = sim.forces().prefetch().partners();
    t.prefetch_records = sim.forces().prefetch().records();
    const auto& now = sim.timers();
    t.kernels.neighbor = now.neighbor - timers_before.neighbor;
    t.kernels.pair = now.pair - timers_before.pair;
    t.kernels.reduce = now.reduce - timers_before.reduce;
    t.kernels.integrate = now.integrate - timers_before.integrate;
    t.kernels.output = now.output - timers_before.output;
    t.earlier = ctx.state.timings;
    return t;
  };

  std::int64_t checkpoint_step = ctx.resumed ? sim.step_count() : -1;  // of the newest on disk
  double checkpoint_wall = t_start;
  // The checkpoint carries the timings up to `t` (by default, now).
  auto checkpoint = [&](const io::RunTimings* t = nullptr) {
    ctx.state.vtk_frames = vtk.frames_written();
    const io::TimingTotals earlier = ctx.state.timings;
    ctx.state.timings = t ? t->totals() : timings_now().totals();
    io::write_checkpoint(ckpt, sim, ctx.state,
                         ctx.newest_checkpoint_unreadable ? fs::path{} : ckpt_prev);
    ctx.state.timings = earlier;
    ctx.newest_checkpoint_unreadable = false;
    checkpoint_step = sim.step_count();
    checkpoint_wall = omp_get_wtime();
  };

  auto due = [&](std::int64_t k) { return k > 0 && sim.step_count() % k == 0; };
  auto observe = [&](bool first) {
    const double t0 = omp_get_wtime();
    const bool final_step = sim.step_count() >= total_steps;
    if (first || due(k_thermo) || final_step) {
      if (!(ctx.resumed && first)) {
        const auto s = engine::compute_thermo(sim);
        rows.push_back(thermo.write(s));
        print_thermo(out, s);
      }
    }
    if (!first && due(k_corr) &&
        (p.shear.rate > 0.0 ? sim.strain() : sim.time()) >= steady_from - 1e-12) {
      // Each sample on its own, then added: the sum is the same whichever samples a resume
      // keeps (keep_window_samples).
      engine::VelocityCorrelation one(ctx.state.correlation.r_max(), ctx.state.correlation.bins());
      one.add_sample(sim.particles().position, engine::nonaffine_velocities(sim), sim.box());
      ctx.state.correlation.add(one);
      if (window_moves)
        ctx.state.correlation_samples.push_back(
            {p.shear.rate > 0.0 ? sim.strain() : sim.time(), std::move(one)});
    }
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
    if (!first && due(k_ckpt) && !final_step) checkpoint();  // the last one after the loop
    sim.timers().output += omp_get_wtime() - t0;
  };

  // The progress line: on a terminal four times a second, otherwise every progress_seconds.
  double progress_wall = t_start;
  auto show_progress = [&]() {
    if (!(p.output.progress_seconds > 0.0)) return;
    const double now = omp_get_wtime();
    const double every = log.terminal() ? 0.25 : p.output.progress_seconds;
    if (now - progress_wall < every) return;
    progress_wall = now;
    Progress pr;
    pr.step = sim.step_count();
    pr.total_steps = total_steps;
    pr.strain = sim.strain();
    pr.target_strain = p.shear.strain;
    pr.steps_per_second = static_cast<double>(sim.step_count() - step_before) / (now - t_start);
    if (log.terminal()) {
      log.show_progress(progress_text(pr));
    } else {
      out << "progress: " << progress_text(pr) << "\n";
      out.flush();
    }
  };

  out << fmt::format(
      "densa {}: N = {}, phi = {}, L = {:.6g}, dt = {:.4g}, {} steps to strain {}{}, "
      "{} threads\n",
      DENSA_VERSION, p.system.n, p.system.phi, sim.box().length(), dt,
      total_steps - sim.step_count(), p.shear.strain,
      ctx.resumed
          ? fmt::format(" (resumed at step {}, strain {:.6g})", sim.step_count(), sim.strain())
          : std::string(),
      ctx.threads);
  print_thermo_header(out);

  t_start = omp_get_wtime();
  checkpoint_wall = progress_wall = t_start;
  std::string status = "completed";
  int code = 0;
  int signal = 0;
  try {
    observe(true);
    std::int64_t batch = 1;
    while (sim.step_count() < total_steps) {
      signal = stop_requested();
      if (signal != 0) break;
      // The steps up to the next one observe() reads, in batches (Simulation::run_steps: each
      // step's particle pass opens the next); only a step whose stress or contact network is
      // read records the pair detail.
      const std::int64_t now = sim.step_count();
      std::int64_t next = total_steps;
      for (const std::int64_t k : {k_thermo, k_vtk, k_render, k_ckpt, k_corr})
        if (k > 0) next = std::min(next, (now / k + 1) * k);
      const std::int64_t end = std::min(next, now + batch);
      auto due_at = [&](std::int64_t k) { return k > 0 && end % k == 0; };
      const bool observed = end == next;
      const double b0 = omp_get_wtime();
      sim.run_steps(end - now, observed && (due_at(k_thermo) || due_at(k_vtk) || due_at(k_render) ||
                                            end >= total_steps));
      batch = next_batch(end - now, omp_get_wtime() - b0);
      if (observed) observe(false);
      if (p.output.checkpoint_minutes > 0.0 && sim.step_count() < total_steps &&
          checkpoint_step != sim.step_count() &&
          omp_get_wtime() - checkpoint_wall >= 60.0 * p.output.checkpoint_minutes) {
        const double t0 = omp_get_wtime();
        checkpoint();
        sim.timers().output += omp_get_wtime() - t0;
      }
      show_progress();
    }
    if (signal != 0) {
      status = "interrupted";
      code = 4;
    }
  } catch (const PhysicsError& e) {
    status = std::string("failed: ") + e.what();
    code = 3;
    const std::string diag = fmt::format("densa: run failed physically: {}\n", e.what());
    log.err() << diag;
    io::write_text_file(ctx.dir / "failure.txt", diag);
    // The last periodic checkpoint stays as it is; the broken state goes next to it.
    try {
      io::write_checkpoint(ctx.dir / "checkpoint_failed.bin", sim, ctx.state);
    } catch (const std::exception&) {
    }
  }

  // The loop's timings end here: the last checkpoint carries them as the summary gives them, so
  // a resume adds to exactly these.
  const io::RunTimings t = timings_now();
  if (code != 3) checkpoint(&t);
  if (code == 4)
    log.err() << fmt::format(
        "densa: interrupted by {} at step {} (strain {:.6g}); checkpoint written, `densa resume "
        "{}` continues the run\n",
        signal_name(signal), sim.step_count(), sim.strain(), ctx.dir.string());
  const nlohmann::json summary = io::make_summary(p, rows, ctx.state.correlation, t, status);
  io::write_text_file(ctx.dir / "summary.json", summary.dump(2) + "\n");
  if (ctx.state.correlation.samples() > 0)
    io::write_velocity_correlation(ctx.dir / "velocity_correlation.csv", ctx.state.correlation);
  print_end_summary(out, t, summary);
  return code;
}

}  // namespace densa::app
