// Micro-benchmarks of the step loop's kernels, parameterised by N and phi (x100):
// cell-list build, pair-list build, Verlet rebuild, the force pass (pairs + per-particle sums), a
// whole step, ten systems stepped in turn (the pair loop without a learnt branch history), the
// per-particle pass and the drift alone, the stress and the thermo sample; and the waits of a
// team of two with a lopsided split of the pair list. Run:
// build/bench/densa_microbench
// --benchmark_filter=...
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "bench/bench_systems.hpp"
#include "engine/force_pass/drift.hpp"
#include "engine/neighbors/cell_list.hpp"
#include "engine/observables/stress.hpp"
#include "engine/observables/thermo.hpp"
#include "engine/simulation.hpp"

namespace {

using densa::bench::bench_params;
using densa::bench::sizes;
using densa::engine::Drift;
using densa::engine::ForceCompute;
using densa::engine::PairRanges;
using densa::engine::Parameters;
using densa::engine::ParticleStore;
using densa::engine::Simulation;
using densa::engine::Vec3;

// One packed system per (N, phi, lubrication): packing is not what is measured.
Simulation& system_for(std::int64_t n, std::int64_t phi100, bool lubrication) {
  static std::map<std::tuple<std::int64_t, std::int64_t, bool>, std::unique_ptr<Simulation>> cache;
  auto& slot = cache[{n, phi100, lubrication}];
  if (!slot) {
    slot = std::make_unique<Simulation>(bench_params(n, phi100, lubrication));
    slot->run_steps(100);
  }
  return *slot;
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

// The pair list's build alone (cell list, search, the springs carried over, the incidence
// lists), from the state of the system's last build: what BM_NeighborRebuild spends beyond its
// force evaluation and the occasional spatial sort.
void BM_PairListBuild(benchmark::State& state) {
  Simulation& sim = system_for(state.range(0), state.range(1), true);
  const Parameters& p = sim.params();
  const densa::engine::PairCutoff cutoff{
      p.lubrication.h_cut, p.run.skin * std::min(p.system.radius_small, p.system.radius_large)};
  const double max_radius = std::max(p.system.radius_small, p.system.radius_large);
  densa::engine::PairList list = sim.pairs();
  for (auto _ : state) {
    list.build(sim.particles(), sim.box(), cutoff, max_radius);
    benchmark::DoNotOptimize(list.first().data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["pairs"] = static_cast<double>(list.size());
}
BENCHMARK(BM_PairListBuild)->Apply(sizes)->Unit(benchmark::kMicrosecond);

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

// A team of two with a lopsided split of the pair list, 95 % of the pairs for thread 0, step by
// step (N = 2000, phi = 0.55, a third active): thread 1 then waits at the barrier after the pair
// pass for about as long as thread 0's pair pass is longer than its own, since the barrier after
// the drift starts both pair passes together (engine::ThreadPhases). Counters, in us per step:
// each thread's pair pass (pairs0_us, pairs1_us) and thread 1's wait after it (wait1_us); and
// wait_over_lag, that wait over the difference of the two pair passes (near 1 on a quiet
// machine; a loaded one takes a thread's core away at times of its own). The shares are set again
// before every step, so that the rebalancing does not even them out.
void BM_StepLopsidedShares(benchmark::State& state) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
  static std::unique_ptr<Simulation> sim;
  if (!sim) {
    Parameters p;
    p.system.n = 2000;
    p.system.phi = 0.55;
    p.active.fraction = 0.3;
    p.active.force = 1.0;
    sim = std::make_unique<Simulation>(p);
    sim->set_pair_detail(false);
  }
  sim->set_pair_shares({0.95, 0.05});
  sim->step();  // the split in place, and a team of two
  const std::vector<densa::engine::ThreadPhases> before = sim->forces().timing().thread_phases();
  for (auto _ : state) {
    sim->set_pair_shares({0.95, 0.05});
    sim->step();
  }
  const std::vector<densa::engine::ThreadPhases>& now = sim->forces().timing().thread_phases();
  omp_set_num_threads(threads);
  if (now.size() < 2 || before.size() < 2) {
    state.SkipWithError("no team of two (OMP_NUM_THREADS=1?)");
    return;
  }
  const densa::engine::ThreadPhases t0 = now[0].since(before[0]), t1 = now[1].since(before[1]);
  const double it = static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations() * 2000);
  state.counters["pairs0_us"] = 1e6 * t0.pairs / it;
  state.counters["pairs1_us"] = 1e6 * t1.pairs / it;
  state.counters["wait1_us"] = 1e6 * t1.wait_after_pairs / it;
  state.counters["wait_over_lag"] = t1.wait_after_pairs / (t0.pairs - t1.pairs);
}
BENCHMARK(BM_StepLopsidedShares)->Unit(benchmark::kMicrosecond);

// Ten systems of N particles with different seeds, stepped in turn. The branch predictor
// learns the pair loop's outcomes of one N = 10^3 system from step to step (about 5000 pairs),
// which no larger system allows; in turn, ten such systems do not allow it either, while their
// data still fit in the caches. Compare pair_us with BM_Step/full at the same N: the difference
// is what the pair loop's unpredictable branches cost (1.15-1.24 times BM_Step/full/1000/56's
// pair_us on the 2-vCPU machine of docs/performance.md, "Profiling a run").
void BM_StepTenSystemsInTurn(benchmark::State& state) {
  static std::map<std::pair<std::int64_t, std::int64_t>, std::vector<std::unique_ptr<Simulation>>>
      cache;
  auto& systems = cache[{state.range(0), state.range(1)}];
  if (systems.empty()) {
    for (std::int64_t seed = 1; seed <= 10; ++seed) {
      Parameters p = bench_params(state.range(0), state.range(1), true);
      p.system.seed = seed;
      systems.push_back(std::make_unique<Simulation>(p));
      systems.back()->run_steps(100);
      systems.back()->set_pair_detail(false);
    }
  }
  double pair_before = 0.0;
  for (const auto& sim : systems) pair_before += sim->timers().pair;
  for (auto _ : state)
    for (const auto& sim : systems) sim->step();
  double pair_after = 0.0;
  for (const auto& sim : systems) pair_after += sim->timers().pair;
  const double system_steps = 10.0 * static_cast<double>(state.iterations());
  state.SetItemsProcessed(10 * state.iterations() * state.range(0));            // particle-steps
  state.counters["pair_us"] = 1e6 * (pair_after - pair_before) / system_steps;  // per system step
}
BENCHMARK(BM_StepTenSystemsInTurn)->Args({1000, 56})->Unit(benchmark::kMicrosecond);

// The step's two passes over particles alone, on one thread, each on a packed system of its own
// (they change its state): the per-particle pass (engine/force_pass/particle_pass.cpp: the pair
// sums, drag, activity, external force and the closing half kick) and the drift
// (engine/force_pass/drift.cpp: the opening half kick, the move and the skin's displacement). In a
// step they follow the pair pass, which has just had the same particles in cache; alone, they read
// them from wherever the previous pass left them, so from N = 10^4 up their arrays come from L3 and
// memory. per_particle: seconds per particle (printed in ns).
Simulation& own_system_for(std::int64_t n, std::int64_t phi100, const std::string& user) {
  static std::map<std::tuple<std::int64_t, std::int64_t, std::string>, std::unique_ptr<Simulation>>
      cache;
  auto& slot = cache[{n, phi100, user}];
  if (!slot) {
    slot = std::make_unique<Simulation>(bench_params(n, phi100, true));
    slot->run_steps(100);
  }
  return *slot;
}

void count_particles(benchmark::State& state, std::size_t n) {
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  state.counters["per_particle"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
}

// detail: an observed step's pass, which sums every particle's pair records in pair order;
// without it, an unobserved step's, which takes the sums the pair pass added up (here zero: the
// evaluation before the loop cleared them, and the arithmetic is the same).
void BM_ParticlePass(benchmark::State& state, bool detail) {
  Simulation& sim = own_system_for(state.range(0), state.range(1), "particle pass");
  ParticleStore& p = sim.particles();
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);  // one range of pairs: no cut particles
  ForceCompute forces(sim.params());
  forces.compute(p, sim.pairs(), sim.box(), sim.activity(), sim.time(), sim.dt(), 0.0, detail);
  const double half_kick = 0.5 * sim.dt();
  for (auto _ : state) {
    const bool finite = forces.particle_pass(p, sim.pairs(), sim.box(), sim.activity(), sim.time(),
                                             half_kick, detail, 0, 1);
    benchmark::DoNotOptimize(finite);
  }
  omp_set_num_threads(threads);
  count_particles(state, p.size());
}
BENCHMARK_CAPTURE(BM_ParticlePass, unobserved, false)->Apply(sizes)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ParticlePass, observed, true)->Apply(sizes)->Unit(benchmark::kMicrosecond);

// Forces and torques zero, so that the velocities stay those of the state over many iterations
// (the arithmetic is the same).
void BM_Drift(benchmark::State& state) {
  Simulation& sim = own_system_for(state.range(0), state.range(1), "drift");
  ParticleStore& p = sim.particles();
  std::fill(p.force.begin(), p.force.end(), Vec3{});
  std::fill(p.torque.begin(), p.torque.end(), Vec3{});
  std::vector<Drift::ThreadResult> results(1);
  const PairRanges one_thread;  // no ranges: the drift of a thread alone, in store order
  Drift drift(p, one_thread, sim.forces().size_classes(), sim.box(), sim.dt(),
              sim.params().shear.rate, results, [](double) { return false; });
  for (auto _ : state) {
    drift.run(0, 1);
    benchmark::DoNotOptimize(results.data());
  }
  count_particles(state, p.size());
}
BENCHMARK(BM_Drift)->Apply(sizes)->Unit(benchmark::kMicrosecond);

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
