#include "app/commands.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include "app/start_from.hpp"
#include "app/stop_signal.hpp"
#include "app/thread_count.hpp"
#include "engine/errors.hpp"
#include "engine/simulation.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "io/run_directory.hpp"
#include "io/run_lock.hpp"

namespace densa::app {

namespace fs = std::filesystem;

void validate_output(const engine::Parameters& p) {
  const std::pair<const char*, double> cadences[] = {
      {"output.thermo_every", p.output.thermo_every},
      {"output.vtk_every", p.output.vtk_every},
      {"output.render_every", p.output.render_every},
      {"output.checkpoint_every", p.output.checkpoint_every},
      {"output.checkpoint_minutes", p.output.checkpoint_minutes},
      {"output.progress_seconds", p.output.progress_seconds},
      {"analysis.correlation_every", p.analysis.correlation_every}};
  for (const auto& [key, v] : cadences)
    if (!(v >= 0.0) || !std::isfinite(v))
      throw InputError(fmt::format("{} must be >= 0 (got {})", key, v));
  if (p.analysis.blocks < 2)
    throw InputError(
        fmt::format("analysis.blocks must be >= 2 (got {}): an error bar needs at least two blocks",
                    p.analysis.blocks));
  if (p.analysis.theta_blocks < 1 || p.analysis.theta_blocks > 64)
    throw InputError("analysis.theta_blocks must be in [1, 64]");
  if (p.analysis.correlation_bins < 1 || p.analysis.correlation_bins > 100000)
    throw InputError("analysis.correlation_bins must be in [1, 100000]");
  if (p.output.dir.empty()) throw InputError("output.dir must not be empty");
}

int run_command(const RunArgs& args, const RenderHook& render) {
  const StopSignals signals;
  engine::Parameters p = io::load_config(args.config, args.overrides);
  if (!args.out.empty()) {
    if (!io::is_valid_utf8(args.out))
      throw InputError("--out: the directory name is not valid UTF-8");
    p.output.dir = args.out;
  }
  if (args.threads) {
    check_thread_count(*args.threads, 0, "--threads");
    p.run.threads = *args.threads;
  }
  check_thread_count(p.run.threads, 0, "run.threads");
  if (args.force) p.run.force = true;
  validate_output(p);
  engine::Simulation::validate(p);
  const int threads = use_threads(static_cast<int>(p.run.threads), std::cerr);
  // Everything that can be refused is checked before the first file is written; a directory
  // made here is removed again if the run is refused before writing into it.
  const fs::path dir = p.output.dir;
  std::error_code ec;
  const bool existed = fs::exists(dir, ec);
  if (existed && !fs::is_directory(dir, ec))
    throw InputError(fmt::format("--out '{}' is a file, not a directory", dir.string()));
  fs::create_directories(dir, ec);
  if (ec)
    throw InputError(
        fmt::format("cannot create output directory '{}': {}", p.output.dir, ec.message()));
  std::ostringstream warnings;  // printed now, and into log.txt once it is open
  std::optional<io::RunLock> lock;
  RunContext ctx;
  try {
    lock.emplace(io::RunLock::acquire(dir, warnings));
    std::cerr << warnings.str();
    if (io::holds_run(dir) && !args.overwrite)
      throw InputError(fmt::format(
          "'{}' already holds a run (thermo.csv, checkpoints or frames): `densa resume {}` "
          "continues it, `--overwrite` replaces it",
          dir.string(), dir.string()));
    ctx.sim = args.from.empty() ? std::make_unique<engine::Simulation>(p)
                                : simulation_from(p, args.from, dir);
  } catch (...) {
    lock.reset();
    if (!existed) fs::remove(dir, ec);  // only if still empty
    throw;
  }
  if (args.overwrite) io::remove_run_outputs(dir);
  RunLog log(dir / "log.txt", false);
  log.record(warnings.str());
  ctx.config = ctx.sim->params();
  ctx.dir = dir;
  ctx.threads = threads;
  ctx.render = render;
  ctx.log = &log;
  return run_loop(ctx);
}

int resume_command(const ResumeArgs& args, const RenderHook& render) {
  const StopSignals signals;
  const fs::path dir = args.dir;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(fmt::format("cannot resume '{}': no such run directory", dir.string()));
  std::ostringstream warnings;  // printed now, and into log.txt once it is open
  io::RunLock lock = io::RunLock::acquire(dir, warnings);
  std::cerr << warnings.str();
  const std::size_t lock_warnings = warnings.str().size();
  bool from_previous = false;
  io::LoadedCheckpoint ck = io::read_run_checkpoint(dir, warnings, from_previous);
  std::cerr << warnings.str().substr(lock_warnings);
  engine::Parameters p = ck.sim->params();
  if (args.strain) {
    if (!(*args.strain >= 0.0) || !std::isfinite(*args.strain))
      throw InputError(fmt::format("--strain must be a number >= 0 (got {})", *args.strain));
    // The run's end in steps, as the run loop counts them: never before the step reached.
    const double per_step = p.shear.rate > 0.0 ? p.shear.rate * ck.sim->dt() : ck.sim->dt();
    if (std::llround(*args.strain / per_step) < ck.sim->step_count())
      throw InputError(fmt::format(
          "--strain {}: the run has already reached strain {:.6g} (step {}); a resume can only "
          "go on from there",
          *args.strain, ck.sim->strain(), ck.sim->step_count()));
    p.shear.strain = *args.strain;
  }
  if (args.threads) {
    check_thread_count(*args.threads, 0, "--threads");
    p.run.threads = *args.threads;
  }
  p.output.dir = dir.string();
  const int threads = use_threads(static_cast<int>(p.run.threads), std::cerr);
  RunLog log(dir / "log.txt", true);
  log.record(warnings.str());
  RunContext ctx;
  // The config the run was started with, with this resume's length and threads.
  ctx.config = ck.params;
  ctx.config.shear.strain = p.shear.strain;
  ctx.config.run.threads = p.run.threads;
  ctx.config.output.dir = p.output.dir;
  ctx.sim = std::move(ck.sim);
  ctx.sim->set_target_params(p);
  ctx.state = std::move(ck.state);
  ctx.dir = dir;
  ctx.resumed = true;
  ctx.newest_checkpoint_unreadable = from_previous;
  ctx.threads = threads;
  ctx.render = render;
  ctx.log = &log;
  return run_loop(ctx);
}

}  // namespace densa::app
