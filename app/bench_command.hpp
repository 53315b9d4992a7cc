// `densa bench`: the whole-run benchmark. Runs the step loop of built-in cases (or configs)
// with 1 and 2 threads and prints steps/s, particle-steps/s, CPU-seconds per unit strain, pair
// evaluations per second, peak RSS and the per-kernel split, as text and JSON.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "engine/parallel/prefetch.hpp"
#include "engine/parameters.hpp"

namespace densa::app {

void register_bench_command(CLI::App& app, int& exit_code);

// The parameters of a bench case: "contact" and "full" are built in (the paper's system,
// N = 1000, phi = 0.56, dt = 2e-3, mu_p = 1; contact + drag only, or the full model with 30 %
// active), anything else is a config file; then the --set overrides.
engine::Parameters bench_case_params(const std::string& name,
                                     const std::vector<std::string>& overrides);

// One entry of the list each round of `densa bench --rounds` goes through: a case, a thread
// count, a prefetch mode, and the CPU a pinned 1-thread entry runs on (--per-cpu; -1: not
// pinned).
struct BenchEntry {
  std::size_t case_index = 0;
  int threads = 1;
  engine::PrefetchMode mode = engine::PrefetchMode::automatic;
  int cpu = -1;
};

// Ratios taken inside each round, so that a machine whose speed drifts from minute to minute
// cancels out of them (one value per round):
// - to_first_case: to the first case's entry with the same threads, prefetch and CPU (the cost
//   per particle-step against N; empty for the first case's own entries);
// - to_one_thread: for a multi-thread entry, to its case's 1-thread speed with the same
//   prefetch: with --per-cpu the mean of its 1-thread entries pinned on each CPU (2.0 is a
//   perfect 2 threads on 2 CPUs, whatever each CPU's speed); empty for 1-thread entries.
struct BenchRatios {
  std::vector<double> to_first_case, to_one_thread;
};
// speed[round][entry]: particle-steps per second.
std::vector<BenchRatios> bench_ratios(const std::vector<BenchEntry>& entries,
                                      const std::vector<std::vector<double>>& speed);

}  // namespace densa::app
