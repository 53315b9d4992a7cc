// The subcommands of the `densa` program. Each returns the process exit code (SPEC §3):
// 0 success, 2 bad input, 3 a run that failed physically.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/run_loop.hpp"

namespace densa::app {

struct RunArgs {
  std::string config;
  std::vector<std::string> overrides;
  std::string out;
  int threads = 0;
  bool force = false;
  std::string from;  // a run directory or checkpoint to start from (app/start_from.hpp)
};

struct ResumeArgs {
  std::string dir;
  std::optional<double> strain;
  int threads = 0;
};

int run_command(const RunArgs& args, const RenderHook& render);
int resume_command(const ResumeArgs& args, const RenderHook& render);

// The checks of the output and analysis keys that `densa run` makes before anything is written
// (InputError naming the key); Simulation::validate checks the rest.
void validate_output(const engine::Parameters& p);

// Sets the OpenMP thread count (0: keep the default) and returns the count in use.
int use_threads(int requested);

}  // namespace densa::app
