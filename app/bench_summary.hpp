// The summary of `densa bench --rounds R` (or --per-cpu): the list of entries each round goes
// through, and per entry its median speed over the rounds with its spread, and the medians of its
// ratios to the first case and to one thread, taken inside each round.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/parallel/prefetch.hpp"

namespace densa::app {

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

// Per entry: the median speed and its spread over the rounds, and the medians of the ratios of
// bench_ratios(). labels[c], sizes[c]: case c's name in the table and its N.
void print_round_summary(const std::vector<std::string>& labels,
                         const std::vector<std::int64_t>& sizes,
                         const std::vector<BenchEntry>& entries,
                         const std::vector<std::vector<double>>& speed);

}  // namespace densa::app
