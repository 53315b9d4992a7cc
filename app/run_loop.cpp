#include "app/run_loop.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "app/progress.hpp"
#include "app/run_console.hpp"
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

// The step loop of one run: the writers of its outputs, its cadences in steps, and the
// timings of this process (from the baselines taken when it starts).
class RunLoop {
 public:
  explicit RunLoop(RunContext& ctx);
  int run();

 private:
  // The cadences in steps (0: off) and the step the run ends at.
  struct Cadences {
    std::int64_t total_steps, thermo, vtk, render, checkpoint, correlation;
  };
  static Cadences cadences_of(const Parameters& p, double dt, bool render);

  io::RunTimings timings_now() const;
  void checkpoint(const io::RunTimings* t = nullptr);
  bool due(std::int64_t k) const { return k > 0 && sim_.step_count() % k == 0; }
  void observe(bool first);
  void write_thermo(bool first, bool final_step);
  void sample_correlation();
  void write_frames(bool first, bool final_step);
  void print_banner();
  int step_to_end();
  std::int64_t step_batch(std::int64_t batch);
  void checkpoint_on_clock();
  void show_progress();
  void record_failure(const PhysicsError& e);
  int finish(int code, const std::string& status, int signal);

  RunContext& ctx_;
  RunLog& log_;
  std::ostream& out_;
  engine::Simulation& sim_;
  const Parameters& p_;
  const fs::path thermo_file_, ckpt_, ckpt_prev_;
  io::ThermoWriter thermo_;
  std::vector<engine::ThermoSample> rows_;
  io::VtkSeriesWriter vtk_;
  const double dt_;
  const Cadences k_;
  const bool window_moves_;  // the steady window is the second half of the run
  const double steady_from_;
  // This process's baselines: the timings since them are its own.
  engine::KernelTimers timers_before_;
  engine::TeamWaits waits_before_;
  std::vector<engine::ThreadPhases> phases_before_;
  std::int64_t step_before_ = 0, builds_before_ = 0;
  double t_start_ = 0.0;
  std::int64_t checkpoint_step_ = -1;  // of the newest checkpoint on disk
  double checkpoint_wall_ = 0.0;
  double progress_wall_ = 0.0;
};

RunLoop::Cadences RunLoop::cadences_of(const Parameters& p, double dt, bool render) {
  const double per_step = p.shear.rate > 0.0 ? p.shear.rate * dt : dt;
  return {static_cast<std::int64_t>(std::llround(p.shear.strain / per_step)),
          steps_per_interval(p, dt, p.output.thermo_every),
          steps_per_interval(p, dt, p.output.vtk_every),
          render ? steps_per_interval(p, dt, p.output.render_every) : 0,
          steps_per_interval(p, dt, p.output.checkpoint_every),
          steps_per_interval(p, dt, p.analysis.correlation_every)};
}

RunLoop::RunLoop(RunContext& ctx)
    : ctx_(ctx),
      log_(*ctx.log),
      out_(log_.out()),
      sim_(*ctx.sim),
      p_(sim_.params()),
      thermo_file_(ctx.dir / "thermo.csv"),
      ckpt_(io::checkpoint_file(ctx.dir)),
      ckpt_prev_(io::previous_checkpoint_file(ctx.dir)),
      thermo_(ctx.resumed ? io::ThermoWriter::resume(thermo_file_, sim_.step_count())
                          : io::ThermoWriter::create(thermo_file_)),
      rows_(ctx.resumed ? io::read_thermo(thermo_file_) : std::vector<engine::ThermoSample>{}),
      vtk_(ctx.dir, p_.output.vtk_lubrication_pairs),
      dt_(sim_.dt()),
      k_(cadences_of(p_, dt_, static_cast<bool>(ctx.render))),
      window_moves_(p_.analysis.steady_start < 0.0),
      steady_from_(window_moves_ ? 0.5 * p_.shear.strain : p_.analysis.steady_start) {
  if (ctx.resumed) vtk_.open_for_resume(sim_.strain());
  io::write_text_file(ctx.dir / "config.toml", io::config_to_toml(ctx.config));
  if (!ctx.resumed)
    ctx.state.correlation = engine::VelocityCorrelation(
        0.5 * sim_.box().length(), static_cast<int>(p_.analysis.correlation_bins));
  if (ctx.resumed) keep_window_samples(ctx.state, steady_from_);
  timers_before_ = sim_.timers();
  waits_before_ = sim_.forces().timing().team_waits();
  phases_before_ = sim_.forces().timing().thread_phases();
  step_before_ = sim_.step_count();
  builds_before_ = sim_.neighbor_builds();
  t_start_ = omp_get_wtime();
  checkpoint_step_ = ctx.resumed ? sim_.step_count() : -1;
  checkpoint_wall_ = t_start_;
  progress_wall_ = t_start_;
}

// This process's timings so far, with the earlier processes' (ctx.state.timings) beside them.
io::RunTimings RunLoop::timings_now() const {
  io::RunTimings t;
  const auto& forces = sim_.forces();
  t.steps = sim_.step_count() - step_before_;
  t.loop_seconds = omp_get_wtime() - t_start_;
  t.particles = static_cast<std::int64_t>(sim_.particles().size());
  t.threads = ctx_.threads;
  t.neighbor_builds = sim_.neighbor_builds() - builds_before_;
  t.load_imbalance = forces.timing().pair_load_imbalance();
  t.team_waits = forces.timing().team_waits().since(waits_before_);
  t.thread_phases =
      io::thread_phases_json(forces.timing().thread_phases(), phases_before_, t.threads);
  t.pair_shares = forces.pair_ranges().shares();
  t.pair_rebalances = forces.pair_ranges().rebalances();
  t.prefetch = p_.run.prefetch;
  t.prefetch_partners = forces.prefetch().partners();
  t.prefetch_records = forces.prefetch().records();
  const auto& now = sim_.timers();
  t.kernels.neighbor = now.neighbor - timers_before_.neighbor;
  t.kernels.pair = now.pair - timers_before_.pair;
  t.kernels.reduce = now.reduce - timers_before_.reduce;
  t.kernels.integrate = now.integrate - timers_before_.integrate;
  t.kernels.output = now.output - timers_before_.output;
  t.earlier = ctx_.state.timings;
  return t;
}

// The checkpoint carries the timings up to `t` (by default, now).
void RunLoop::checkpoint(const io::RunTimings* t) {
  ctx_.state.vtk_frames = vtk_.frames_written();
  const io::TimingTotals earlier = ctx_.state.timings;
  ctx_.state.timings = t ? t->totals() : timings_now().totals();
  io::write_checkpoint(ckpt_, sim_, ctx_.state,
                       ctx_.newest_checkpoint_unreadable ? fs::path{} : ckpt_prev_);
  ctx_.state.timings = earlier;
  ctx_.newest_checkpoint_unreadable = false;
  checkpoint_step_ = sim_.step_count();
  checkpoint_wall_ = omp_get_wtime();
}

// The observers due at this step (`first`: the step the loop starts at).
void RunLoop::observe(bool first) {
  const double t0 = omp_get_wtime();
  const bool final_step = sim_.step_count() >= k_.total_steps;
  write_thermo(first, final_step);
  if (!first && due(k_.correlation) &&
      (p_.shear.rate > 0.0 ? sim_.strain() : sim_.time()) >= steady_from_ - 1e-12)
    sample_correlation();
  write_frames(first, final_step);
  if (!first && due(k_.checkpoint) && !final_step) checkpoint();  // the last one after the loop
  sim_.timers().output += omp_get_wtime() - t0;
}

// A thermo row at its cadence, at the first step (not again on a resume) and at the last.
void RunLoop::write_thermo(bool first, bool final_step) {
  if (!(first || due(k_.thermo) || final_step)) return;
  if (ctx_.resumed && first) return;
  const auto s = engine::compute_thermo(sim_);
  rows_.push_back(thermo_.write(s));
  print_thermo(out_, s);
}

// Each sample on its own, then added: the sum is the same whichever samples a resume keeps
// (keep_window_samples).
void RunLoop::sample_correlation() {
  engine::VelocityCorrelation one(ctx_.state.correlation.r_max(), ctx_.state.correlation.bins());
  one.add_sample(sim_.particles().position, engine::nonaffine_velocities(sim_), sim_.box());
  ctx_.state.correlation.add(one);
  if (window_moves_)
    ctx_.state.correlation_samples.push_back(
        {p_.shear.rate > 0.0 ? sim_.strain() : sim_.time(), std::move(one)});
}

// A VTK frame at its cadence (and at the start of a fresh run), a render at its cadence and at
// the last step.
void RunLoop::write_frames(bool first, bool final_step) {
  const bool want_vtk = (first && !ctx_.resumed && k_.vtk > 0) || (!first && due(k_.vtk));
  const bool want_render = !first && (due(k_.render) || (final_step && k_.render > 0));
  if (!want_vtk && !want_render) return;
  const io::Frame frame = io::make_frame(sim_, p_.output.vtk_lubrication_pairs);
  if (want_vtk) vtk_.write(frame);
  if (want_render) {
    fs::create_directories(ctx_.dir / "render");
    ctx_.render(frame, p_,
                ctx_.dir / "render" / fmt::format("chains_{:06d}.png", ctx_.state.render_frames));
    ++ctx_.state.render_frames;
  }
}

void RunLoop::print_banner() {
  out_ << fmt::format(
      "densa {}: N = {}, phi = {}, L = {:.6g}, dt = {:.4g}, {} steps to strain {}{}, "
      "{} threads\n",
      DENSA_VERSION, p_.system.n, p_.system.phi, sim_.box().length(), dt_,
      k_.total_steps - sim_.step_count(), p_.shear.strain,
      ctx_.resumed
          ? fmt::format(" (resumed at step {}, strain {:.6g})", sim_.step_count(), sim_.strain())
          : std::string(),
      ctx_.threads);
  print_thermo_header(out_);
}

// Steps to the run's end; returns the stop signal that ended it early (0: none).
int RunLoop::step_to_end() {
  std::int64_t batch = 1;
  while (sim_.step_count() < k_.total_steps) {
    const int signal = stop_requested();
    if (signal != 0) return signal;
    batch = step_batch(batch);
    checkpoint_on_clock();
    show_progress();
  }
  return 0;
}

// The steps up to the next one observe() reads, in a batch of at most `batch` steps
// (Simulation::run_steps: each step's particle pass opens the next); only a step whose stress or
// contact network is read records the pair detail. Returns the next batch's size.
std::int64_t RunLoop::step_batch(std::int64_t batch) {
  const std::int64_t now = sim_.step_count();
  std::int64_t next = k_.total_steps;
  for (const std::int64_t k : {k_.thermo, k_.vtk, k_.render, k_.checkpoint, k_.correlation})
    if (k > 0) next = std::min(next, (now / k + 1) * k);
  const std::int64_t end = std::min(next, now + batch);
  auto due_at = [&](std::int64_t k) { return k > 0 && end % k == 0; };
  const bool observed = end == next;
  const double b0 = omp_get_wtime();
  sim_.run_steps(end - now, observed && (due_at(k_.thermo) || due_at(k_.vtk) || due_at(k_.render) ||
                                         end >= k_.total_steps));
  const std::int64_t next_size = next_batch(end - now, omp_get_wtime() - b0);
  if (observed) observe(false);
  return next_size;
}

// A checkpoint when output.checkpoint_minutes have passed since the last one.
void RunLoop::checkpoint_on_clock() {
  if (p_.output.checkpoint_minutes > 0.0 && sim_.step_count() < k_.total_steps &&
      checkpoint_step_ != sim_.step_count() &&
      omp_get_wtime() - checkpoint_wall_ >= 60.0 * p_.output.checkpoint_minutes) {
    const double t0 = omp_get_wtime();
    checkpoint();
    sim_.timers().output += omp_get_wtime() - t0;
  }
}

// The progress line: on a terminal four times a second, otherwise every progress_seconds.
void RunLoop::show_progress() {
  if (!(p_.output.progress_seconds > 0.0)) return;
  const double now = omp_get_wtime();
  const double every = log_.terminal() ? 0.25 : p_.output.progress_seconds;
  if (now - progress_wall_ < every) return;
  progress_wall_ = now;
  Progress pr;
  pr.step = sim_.step_count();
  pr.total_steps = k_.total_steps;
  pr.strain = sim_.strain();
  pr.target_strain = p_.shear.strain;
  pr.steps_per_second = static_cast<double>(sim_.step_count() - step_before_) / (now - t_start_);
  if (log_.terminal()) {
    log_.show_progress(progress_text(pr));
  } else {
    out_ << "progress: " << progress_text(pr) << "\n";
    out_.flush();
  }
}

// The diagnostic of a physical failure, and the broken state next to the last periodic
// checkpoint (which stays as it is).
void RunLoop::record_failure(const PhysicsError& e) {
  const std::string diag = fmt::format("densa: run failed physically: {}\n", e.what());
  log_.err() << diag;
  io::write_text_file(ctx_.dir / "failure.txt", diag);
  try {
    io::write_checkpoint(ctx_.dir / "checkpoint_failed.bin", sim_, ctx_.state);
  } catch (const std::exception&) {
  }
}

// The loop's timings end here: the last checkpoint carries them as the summary gives them, so a
// resume adds to exactly these. Then the summary, c(r) and the end-of-run report.
int RunLoop::finish(int code, const std::string& status, int signal) {
  const io::RunTimings t = timings_now();
  if (code != 3) checkpoint(&t);
  if (code == 4)
    log_.err() << fmt::format(
        "densa: interrupted by {} at step {} (strain {:.6g}); checkpoint written, `densa resume "
        "{}` continues the run\n",
        signal_name(signal), sim_.step_count(), sim_.strain(), ctx_.dir.string());
  const nlohmann::json summary = io::make_summary(p_, rows_, ctx_.state.correlation, t, status);
  io::write_text_file(ctx_.dir / "summary.json", summary.dump(2) + "\n");
  if (ctx_.state.correlation.samples() > 0)
    io::write_velocity_correlation(ctx_.dir / "velocity_correlation.csv", ctx_.state.correlation);
  print_end_summary(out_, t, summary);
  return code;
}

int RunLoop::run() {
  print_banner();
  t_start_ = omp_get_wtime();
  checkpoint_wall_ = progress_wall_ = t_start_;
  std::string status = "completed";
  int code = 0;
  int signal = 0;
  try {
    observe(true);
    signal = step_to_end();
    if (signal != 0) {
      status = "interrupted";
      code = 4;
    }
  } catch (const PhysicsError& e) {
    status = std::string("failed: ") + e.what();
    code = 3;
    record_failure(e);
  }
  return finish(code, status, signal);
}

}  // namespace

int run_loop(RunContext& ctx) { return RunLoop(ctx).run(); }

}  // namespace densa::app
