// The benchmarked model and sizes shared by the micro-benchmarks (engine_bench.cpp,
// force_kernel_bench.cpp), so that a kernel timed alone and the step it is compared with are the
// same physics: the full model at N and phi (x100), 30 % active, dt = 2e-3.
#pragma once

#include <benchmark/benchmark.h>

#include <cstdint>

#include "engine/parameters.hpp"

namespace densa::bench {

inline engine::Parameters bench_params(std::int64_t n, std::int64_t phi100, bool lubrication) {
  engine::Parameters p;
  p.system.n = n;
  p.system.phi = static_cast<double>(phi100) / 100.0;
  p.lubrication.enabled = lubrication;
  p.active.fraction = 0.3;
  p.active.force = 0.75;
  p.run.dt = 2e-3;
  return p;
}

// (N, phi x100): 10^3 and 10^4 at 0.50 and 0.56, 10^5 at 0.56.
inline void sizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t n : {1000, 10000})
    for (std::int64_t phi : {50, 56}) b->Args({n, phi});
  b->Args({100000, 56});
}

}  // namespace densa::bench
