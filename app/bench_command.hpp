// `densa bench`: the whole-run benchmark. Runs the step loop of built-in cases (or configs)
// with 1 and 2 threads and prints steps/s, particle-steps/s, CPU-seconds per unit strain, pair
// evaluations per second, peak RSS and the per-kernel split, as text and JSON.
#pragma once

#include <CLI/CLI.hpp>

namespace densa::app {

void register_bench_command(CLI::App& app, int& exit_code);

}  // namespace densa::app
