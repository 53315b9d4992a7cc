// What the machine charges for sharing work between two threads, the costs that decide how
// much a second thread gains at small N (docs/performance.md): the one-way latency of a cache
// line passed between two cores, OpenMP's fork/join and barrier, and the speed-up the machine
// allows a kernel that is perfectly parallel and balanced (its threads' jitter alone).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

namespace {

// Two threads hand an atomic counter back and forth; each hand-over moves its cache line from
// one core to the other. Reports ns per one-way hand-over.
void BM_CoreToCoreLatency(benchmark::State& state) {
  constexpr int kRounds = 20000;
  alignas(64) std::atomic<int> turn{0};
  double ns = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    turn.store(0);
    std::thread partner([&] {
      for (int i = 0; i < kRounds; ++i) {
        while (turn.load(std::memory_order_acquire) != 2 * i + 1) {
        }
        turn.store(2 * i + 2, std::memory_order_release);
      }
    });
    for (int i = 0; i < kRounds; ++i) {
      while (turn.load(std::memory_order_acquire) != 2 * i) {
      }
      turn.store(2 * i + 1, std::memory_order_release);
    }
    partner.join();
    ns += std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() /
          (2.0 * kRounds);
  }
  state.counters["one_way_ns"] = benchmark::Counter(ns, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_CoreToCoreLatency)->UseRealTime()->Unit(benchmark::kMillisecond);

// An empty parallel region with two threads: the fork/join every parallel loop pays.
void BM_OpenMPForkJoin(benchmark::State& state) {
  int sink = 0;
  for (auto _ : state) {
#pragma omp parallel num_threads(2)
    { benchmark::DoNotOptimize(sink); }
  }
}
BENCHMARK(BM_OpenMPForkJoin)->UseRealTime()->Unit(benchmark::kMicrosecond);

// A barrier inside a running region with two threads (the pair pass -> particle pass step).
void BM_OpenMPBarrier(benchmark::State& state) {
  constexpr int kBarriers = 1000;
  double us = 0.0;
  for (auto _ : state) {
    const double t0 = omp_get_wtime();
#pragma omp parallel num_threads(2)
    {
      for (int b = 0; b < kBarriers; ++b) {
#pragma omp barrier
      }
    }
    us += (omp_get_wtime() - t0) * 1e6 / kBarriers;
  }
  state.counters["barrier_us"] = benchmark::Counter(us, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_OpenMPBarrier)->UseRealTime()->Unit(benchmark::kMillisecond);

// A dependent chain of multiply-adds: arithmetic with no memory traffic, the same on every core.
double chain(double x, long links) {
  for (long k = 0; k < links; ++k) x = x * 1.0000001 + 1e-9;
  return x;
}

// Steps of range(0) microseconds of chain() per thread, each ended by a barrier, as densa's
// step ends its pair pass: 1 thread, then 2 threads doing that work each. Nothing is shared and
// the work is equal, so `speedup` = 2 T1 / T2 is the most any step of that length can gain from
// a second thread here; what it lacks of 2 is the threads' jitter (an interrupt, a vCPU taken
// away), which no split of the work can follow. Also: the threads' arrival skew at the barrier
// (mean, 99th percentile over all steps, and the mean as a share of the step).
void BM_PerfectlyParallelSteps(benchmark::State& state) {
  const double step_us = static_cast<double>(state.range(0));
  double x = 1.0;
  long links = 1L << 16;  // calibrated to one step's length
  for (int pass = 0; pass < 3; ++pass) {
    const double t0 = omp_get_wtime();
    x = chain(x, links);
    const double us = (omp_get_wtime() - t0) * 1e6;
    links = std::max(1L, static_cast<long>(static_cast<double>(links) * step_us / us));
  }
  const int steps = std::max(10, static_cast<int>(2e5 / step_us));  // 0.2 s per run
  std::vector<double> arrive(2 * static_cast<std::size_t>(steps)), skew_us;
  double speedup = 0.0;
  for (auto _ : state) {
    const double t0 = omp_get_wtime();
    for (int s = 0; s < steps; ++s) x = chain(x, links);
    const double t1 = omp_get_wtime();
#pragma omp parallel num_threads(2) reduction(+ : x)
    {
      const auto me = static_cast<std::size_t>(omp_get_thread_num());
      double mine = 1.0 + static_cast<double>(me);
      for (int s = 0; s < steps; ++s) {
        mine = chain(mine, links);
        arrive[2 * static_cast<std::size_t>(s) + me] = omp_get_wtime();
#pragma omp barrier
      }
      x += mine;
    }
    const double t2 = omp_get_wtime();
    speedup += 2.0 * (t1 - t0) / (t2 - t1);
    for (std::size_t s = 0; s < static_cast<std::size_t>(steps); ++s)
      skew_us.push_back(std::fabs(arrive[2 * s] - arrive[2 * s + 1]) * 1e6);
  }
  benchmark::DoNotOptimize(x);
  double mean = 0.0;
  for (double v : skew_us) mean += v;
  mean /= static_cast<double>(std::max<std::size_t>(1, skew_us.size()));
  const std::size_t p99 = skew_us.size() * 99 / 100;
  if (p99 < skew_us.size()) std::nth_element(skew_us.begin(), skew_us.begin() + p99, skew_us.end());
  state.counters["speedup"] = benchmark::Counter(speedup, benchmark::Counter::kAvgIterations);
  state.counters["skew_mean_us"] = mean;
  state.counters["skew_p99_us"] = p99 < skew_us.size() ? skew_us[p99] : 0.0;
  state.counters["skew_share"] = mean / step_us;
}
BENCHMARK(BM_PerfectlyParallelSteps)
    ->Arg(500)
    ->Arg(5000)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace
