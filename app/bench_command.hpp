// `densa bench`: the whole-run benchmark. Runs the step loop of built-in cases (or configs)
// with 1 and 2 threads and prints steps/s, particle-steps/s, CPU-seconds per unit strain, pair
// evaluations per second, peak RSS and the per-kernel split, as text and JSON; with several
// rounds or --per-cpu, a summary of the rounds (app/bench_summary.hpp).
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "app/bench_summary.hpp"
#include "engine/parameters.hpp"

namespace densa::app {

void register_bench_command(CLI::App& app, int& exit_code);

// The parameters of a bench case: "contact" and "full" are built in (the paper's system,
// N = 1000, phi = 0.56, dt = 2e-3, mu_p = 1; contact + drag only, or the full model with 30 %
// active), anything else is a config file; then the --set overrides.
engine::Parameters bench_case_params(const std::string& name,
                                     const std::vector<std::string>& overrides);

}  // namespace densa::app
