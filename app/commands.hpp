// The subcommands of the `densa` program. Each returns the process exit code (SPEC §3):
// 0 success, 2 bad input, 3 a run that failed physically.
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
};

struct ResumeArgs {
  std::string dir;
  std::optional<double> strain;
  std::optional<std::int64_t> threads;  // --threads: overrides the run's run.threads
};

int run_command(const RunArgs& args, const RenderHook& render);
int resume_command(const ResumeArgs& args, const RenderHook& render);

}  // namespace densa::app
