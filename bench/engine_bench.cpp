// Micro-benchmarks of the step loop's kernels, parameterised by N and phi (x100):
// cell-list build, Verlet rebuild, the force pass (pairs + per-particle sums), a whole step,
// the stress and the thermo sample. Run: build/bench/densa_microbench --benchmark_filter=...
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "engine/cell_list.hpp"
#include "engine/simulation.hpp"
#include "engine/stress.hpp"
#include "engine/thermo.hpp"

namespace {

using densa::engine::Parameters;
using densa::engine::Simulation;

// One packed system per (N, phi, lubrication): packing is not what is measured.
Simulation& system_for(std::int64_t n, std::int64_t phi100, bool lubrication) {
  static std::map<std::tuple<std::int64_t, std::int64_t, bool>, std::unique_ptr<Simulation>> cache;
  auto& slot = cache[{n, phi100, lubrication}];
  if (!slot) {
    Parameters p;
    p.system.n = n;
    p.system.phi = static_cast<double>(phi100) / 100.0;
    p.lubrication.enabled = lubrication;
    p.active.fraction = 0.3;
    p.active.force = 0.75;
    p.run.dt = 2e-3;
    slot = std::make_unique<Simulation>(p);
    slot->run_steps(100);
  }
  return *slot;
}

void sizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t n : {1000, 10000})
    for (std::int64_t phi : {50, 56}) b->Args({n, phi});
  b->Args({100000, 56});
}

void BM_CellListBuild(benchmark::State& state) {
  Simulation& sim = system_for(state.range(0), state.range(1), true);
  densa::engine::CellList cells;
  for (auto _ : state) {
    cells.build(sim.particles().position, sim.box(), 3.9);
    benchmark::DoNotOptimize(cells.sorted().data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_CellListBuild)->Apply(sizes)->Unit(benchmark::kMicrosecond);

void BM_NeighborRebuild(benchmark::State& state) {
  Simulation& sim = system_for(state.range(0), state.range(1), true);
  for (auto _ : state) sim.refresh();  // rebuild + one force evaluation
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["pairs"] = static_cast<double>(sim.pairs().size());
}
BENCHMARK(BM_NeighborRebuild)->Apply(sizes)->Unit(benchmark::kMicrosecond);

// detail: the step records the per-pair detail, as the observed steps of a run do (thermo,
// frames); without it, as every step between outputs (pair forces into per-particle sums).
void BM_Step(benchmark::State& state, bool lubrication, bool detail) {
  Simulation& sim = system_for(state.range(0), state.range(1), lubrication);
  sim.set_pair_detail(detail);
  const auto before = sim.timers();
  for (auto _ : state) sim.step();
  sim.set_pair_detail(true);
  const auto& now = sim.timers();
  const double it = static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations() * state.range(0));  // particle-steps
  state.counters["pairs"] = static_cast<double>(sim.pairs().size());
  // Per-kernel microseconds per step: the pair kernel, the per-particle reduction, integration.
  state.counters["pair_us"] = 1e6 * (now.pair - before.pair) / it;
  state.counters["reduce_us"] = 1e6 * (now.reduce - before.reduce) / it;
  state.counters["integrate_us"] = 1e6 * (now.integrate - before.integrate) / it;
  state.counters["neighbor_us"] = 1e6 * (now.neighbor - before.neighbor) / it;
}
BENCHMARK_CAPTURE(BM_Step, full, true, false)->Apply(sizes)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Step, contact_only, false, false)->Apply(sizes)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Step, full_observed, true, true)->Apply(sizes)->Unit(benchmark::kMicrosecond);

void BM_Stress(benchmark::State& state) {
  Simulation& sim = system_for(state.range(0), state.range(1), true);
  for (auto _ : state) benchmark::DoNotOptimize(densa::engine::compute_stress(sim));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(sim.pairs().size()));
}
BENCHMARK(BM_Stress)->Apply(sizes)->Unit(benchmark::kMicrosecond);

void BM_Thermo(benchmark::State& state) {
  Simulation& sim = system_for(state.range(0), state.range(1), true);
  for (auto _ : state) benchmark::DoNotOptimize(densa::engine::compute_thermo(sim));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Thermo)->Apply(sizes)->Unit(benchmark::kMicrosecond);

}  // namespace
