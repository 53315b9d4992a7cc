// densa — sheared dense suspensions of frictional, active spheres. The entry point only parses
// the command line and maps errors to exit codes (README, "Running"); the work is in
// app/commands.cpp.
#include <CLI/CLI.hpp>
#include <iostream>

#include "app/commands.hpp"
#include "app/render_hook.hpp"
#include "engine/errors.hpp"
#include "engine/parallel/huge_pages.hpp"

int main(int argc, char** argv) {
  densa::engine::map_large_allocations();  // the peak RSS (engine/parallel/huge_pages.hpp)
  CLI::App app{"densa: sheared dense suspensions of frictional and active spheres"};
  app.set_version_flag("--version", std::string("densa ") + DENSA_VERSION);
  app.require_subcommand(1);
  int exit_code = 0;

  densa::app::RunArgs run;
  auto* run_cmd = app.add_subcommand("run", "run one simulation from a TOML config");
  run_cmd->add_option("config", run.config, "config file (TOML)")->required();
  run_cmd->add_option("--set", run.overrides, "override a key: section.key=value (repeatable)");
  run_cmd->add_option("--out", run.out, "output directory (overrides output.dir)");
  std::int64_t run_threads = 0;
  auto* run_threads_opt = run_cmd->add_option(
      "--threads", run_threads, "OpenMP threads (overrides run.threads; 0: OpenMP's default)");
  run_cmd->add_flag("--force", run.force, "accept a time step beyond the stability limit");
  run_cmd->add_option("--from", run.from,
                      "start from a saved state: a run directory or checkpoint");
  run_cmd->add_flag("--overwrite", run.overwrite,
                    "replace the run already in the output directory (its outputs are removed)");

  densa::app::ResumeArgs resume;
  double resume_strain = -1.0;
  auto* resume_cmd = app.add_subcommand("resume", "continue a run from DIR/checkpoint.bin");
  resume_cmd->add_option("dir", resume.dir, "run directory")->required();
  auto* strain_opt = resume_cmd->add_option("--strain", resume_strain, "new total strain");
  std::int64_t resume_threads = 0;
  auto* resume_threads_opt = resume_cmd->add_option(
      "--threads", resume_threads, "OpenMP threads (overrides the run's run.threads)");

  densa::app::register_extra_commands(app, exit_code);

  try {
    // Subcommands registered with callbacks (render, bench) run inside parse().
    app.parse(argc, argv);
    if (run_cmd->parsed()) {
      if (run_threads_opt->count() > 0) run.threads = run_threads;
      return densa::app::run_command(run, densa::app::render_hook());
    }
    if (resume_cmd->parsed()) {
      if (strain_opt->count() > 0) resume.strain = resume_strain;
      if (resume_threads_opt->count() > 0) resume.threads = resume_threads;
      return densa::app::resume_command(resume, densa::app::render_hook());
    }
    return exit_code;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const densa::InputError& e) {
    std::cerr << "densa: error: " << e.what() << "\n";
    return 2;
  } catch (const densa::PhysicsError& e) {
    std::cerr << "densa: run failed: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "densa: error: " << e.what() << "\n";
    return 2;
  }
}
