#include "app/bench_summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>

namespace densa::app {

std::vector<BenchRatios> bench_ratios(const std::vector<BenchEntry>& entries,
                                      const std::vector<std::vector<double>>& speed) {
  std::vector<BenchRatios> out(entries.size());
  for (const auto& round : speed)
    for (std::size_t e = 0; e < entries.size(); ++e) {
      const BenchEntry& me = entries[e];
      double one = 0.0;
      int ones = 0;
      for (std::size_t o = 0; o < entries.size(); ++o) {
        const BenchEntry& other = entries[o];
        if (me.case_index > 0 && other.case_index == 0 && other.threads == me.threads &&
            other.mode == me.mode && other.cpu == me.cpu)
          out[e].to_first_case.push_back(round[e] / round[o]);
        if (me.threads > 1 && other.case_index == me.case_index && other.threads == 1 &&
            other.mode == me.mode) {
          one += round[o];
          ++ones;
        }
      }
      if (ones > 0) out[e].to_one_thread.push_back(round[e] / (one / ones));
    }
  return out;
}

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

}  // namespace

void print_round_summary(const std::vector<std::string>& labels,
                         const std::vector<std::int64_t>& sizes,
                         const std::vector<BenchEntry>& entries,
                         const std::vector<std::vector<double>>& speed) {
  const std::size_t rounds = speed.size();
  std::cout << fmt::format(
      "\nOver {} round{} (median [min, max]):\n{:<14} {:>7} {:>3} {:>4} {:>4} {:>27} {:>23} "
      "{:>23}\n",
      rounds, rounds > 1 ? "s" : "", "case", "N", "thr", "pf", "cpu", "part-steps/s",
      "/ first case", "/ 1 thread");
  auto spread = [](const std::vector<double>& v, const char* format) {
    if (v.empty()) return std::string("-");
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return fmt::format(fmt::runtime(format), median(v), *lo, *hi);
  };
  const std::vector<BenchRatios> ratios = bench_ratios(entries, speed);
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const BenchEntry& me = entries[e];
    std::vector<double> v;
    for (const auto& round : speed) v.push_back(round[e]);
    std::cout << fmt::format(
        "{:<14} {:>7} {:>3} {:>4} {:>4} {:>27} {:>23} {:>23}\n", labels[me.case_index],
        sizes[me.case_index], me.threads, engine::prefetch_mode_name(me.mode),
        me.cpu >= 0 ? std::to_string(me.cpu) : "all", spread(v, "{:.4g} [{:.4g}, {:.4g}]"),
        spread(ratios[e].to_first_case, "{:.3f} [{:.3f}, {:.3f}]"),
        spread(ratios[e].to_one_thread, "{:.3f} [{:.3f}, {:.3f}]"));
  }
}

}  // namespace densa::app
