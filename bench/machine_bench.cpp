// What the machine charges for sharing work between two threads, the costs that decide how
// much a second thread gains at small N (docs/performance.md): the one-way latency of a cache
// line passed between two cores, and OpenMP's fork/join and barrier.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <atomic>
#include <chrono>
#include <thread>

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

}  // namespace
