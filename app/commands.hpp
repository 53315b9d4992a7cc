// The subcommands of the `densa` program. Each returns the process exit code (README "Exit
// codes"): 0 success, 2 bad input, 3 a run that failed physically, 4 interrupted by SIGTERM or
// SIGINT after writing a checkpoint.
//
// A run directory belongs to one run: `run` refuses one that holds a run's outputs
// (io/run_directory.hpp) unless `overwrite`, which removes them first; `run` and `resume` hold
// DIR/densa.lock while they write (io/run_lock.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/run_loop.hpp"

namespace densa::app {

struct RunArgs {
  std::string config;
  std::vector<std::string> overrides;
  std::string out;
  std::optional<std::int64_t> threads;  // --threads: overrides run.threads (0: OpenMP's default)
  bool force = false;
  std::string from;  // a run directory or checkpoint to start from (app/start_from.hpp)
  bool overwrite = false;
};

struct ResumeArgs {
  std::string dir;
  std::optional<double> strain;
  std::optional<std::int64_t> threads;  // --threads: overrides the run's run.threads
};

int run_command(const RunArgs& args, const RenderHook& render);
int resume_command(const ResumeArgs& args, const RenderHook& render);

// The checks of the output and analysis keys that `densa run` makes before anything is written
// (InputError naming the key); Simulation::validate checks the rest.
void validate_output(const engine::Parameters& p);

}  // namespace densa::app
