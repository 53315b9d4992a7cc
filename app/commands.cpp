#include "app/commands.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <filesystem>
#include <iostream>

#include "app/start_from.hpp"
#include "engine/errors.hpp"
#include "engine/simulation.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"

namespace densa::app {

namespace fs = std::filesystem;

int use_threads(int requested) {
  if (requested > 0) omp_set_num_threads(requested);
  return omp_get_max_threads();
}

void validate_output(const engine::Parameters& p) {
  const std::pair<const char*, double> cadences[] = {
      {"output.thermo_every", p.output.thermo_every},
      {"output.vtk_every", p.output.vtk_every},
      {"output.render_every", p.output.render_every},
      {"output.checkpoint_every", p.output.checkpoint_every},
      {"analysis.correlation_every", p.analysis.correlation_every}};
  for (const auto& [key, v] : cadences)
    if (!(v >= 0.0) || !std::isfinite(v))
      throw InputError(fmt::format("{} must be >= 0 (got {})", key, v));
  if (p.analysis.blocks < 1) throw InputError("analysis.blocks must be >= 1");
  if (p.analysis.theta_blocks < 1 || p.analysis.theta_blocks > 64)
    throw InputError("analysis.theta_blocks must be in [1, 64]");
  if (p.analysis.correlation_bins < 1 || p.analysis.correlation_bins > 100000)
    throw InputError("analysis.correlation_bins must be in [1, 100000]");
  if (p.output.dir.empty()) throw InputError("output.dir must not be empty");
}

int run_command(const RunArgs& args, const RenderHook& render) {
  engine::Parameters p = io::load_config(args.config, args.overrides);
  if (!args.out.empty()) {
    if (!io::is_valid_utf8(args.out))
      throw InputError("--out: the directory name is not valid UTF-8");
    p.output.dir = args.out;
  }
  if (args.threads > 0) p.run.threads = args.threads;
  if (args.force) p.run.force = true;
  validate_output(p);
  engine::Simulation::validate(p);
  const int threads = use_threads(static_cast<int>(p.run.threads));
  // Everything that can be refused is checked before the first file is written.
  RunContext ctx;
  ctx.sim = args.from.empty() ? std::make_unique<engine::Simulation>(p)
                              : simulation_from(p, args.from, p.output.dir);
  ctx.dir = p.output.dir;
  std::error_code ec;
  fs::create_directories(ctx.dir, ec);
  if (ec)
    throw InputError(
        fmt::format("cannot create output directory '{}': {}", p.output.dir, ec.message()));
  ctx.threads = threads;
  ctx.render = render;
  return run_loop(ctx);
}

int resume_command(const ResumeArgs& args, const RenderHook& render) {
  const fs::path dir = args.dir;
  io::LoadedCheckpoint ck = io::read_checkpoint(dir / "checkpoint.bin");
  engine::Parameters p = ck.sim->params();
  if (args.strain) {
    if (!(*args.strain >= 0.0)) throw InputError("--strain must be >= 0");
    p.shear.strain = *args.strain;
  }
  if (args.threads > 0) p.run.threads = args.threads;
  p.output.dir = dir.string();
  const int threads = use_threads(static_cast<int>(p.run.threads));
  // Rebuild the simulation object with the updated run length, keeping the restored state.
  RunContext ctx;
  ctx.sim = std::move(ck.sim);
  ctx.sim->set_target_params(p);
  ctx.state = std::move(ck.state);
  ctx.dir = dir;
  ctx.resumed = true;
  ctx.threads = threads;
  ctx.render = render;
  return run_loop(ctx);
}

}  // namespace densa::app
