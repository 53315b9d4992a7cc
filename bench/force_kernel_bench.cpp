// Micro-benchmarks of each force kernel alone, parameterised by N and phi (x100) like
// bench/engine_bench.cpp (bench/bench_systems.hpp), on the state of a packed system (the full
// model: lubrication, mu_p = 1, 30 % active, dt = 2e-3, after 100 steps):
// - the pair pass's kernels (engine/physics/pair_kernels.hpp and its batched twins,
//   engine/physics/pair_kernels_batch.hpp) in the order the pass runs them
//   (engine/force_pass/pair_pass.cpp), over the system's first kWindow listed pairs, whose data fit
//   in L2 at every N (so the mix of contacts, lubricated pairs and pairs apart is the state's own,
//   and no load waits for memory). Each kernel is fed the inputs the earlier stages computed
//   (precomputed here, outside the timing), so it measures its own arithmetic and branches. Items
//   are the pairs it sees: all listed pairs of the window for the images and the resistances, those
//   in range for the geometry and the surface velocity, the lubricated ones for the lubrication
//   force, the touching ones for the contact force; the counter per_listed_pair is the time over
//   the window's listed pairs. The sum of the six per_listed_pair, against BM_Step's pair_us per
//   listed pair at the same N and phi, says how much of the pass is its arithmetic and how much
//   waiting for memory (docs/performance.md, "Profiling a run", the kernels alone);
// - the activity's run directions, per active particle and step, and a tumble's new direction.
// The Stokes drag is two products per particle inside the per-particle pass; BM_Step's reduce_us
// times that pass whole.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "bench/bench_systems.hpp"
#include "engine/physics/pair_kernels.hpp"
#include "engine/physics/pair_kernels_batch.hpp"
#include "engine/simulation.hpp"

namespace {

namespace eng = densa::engine;

constexpr std::size_t kBatch = 32;     // the pair pass's batch (engine/force_pass/pair_pass.cpp)
constexpr std::size_t kWindow = 5000;  // listed pairs per benchmark (those of N = 10^3)

// The benchmarked system's pairs, and what each stage of the pass computes for them.
struct PairSamples {
  std::unique_ptr<eng::Simulation> sim;
  eng::PairConstants table[4];  // [2 * class_i + class_j], as the pass's table
  eng::ContactModel contact;
  // Every listed pair: stage 1's outputs and stage 2's.
  std::vector<eng::Vec3> r;
  std::vector<double> d2, d, inv_d, xa, ya;
  std::vector<int> cls, y_image;
  std::vector<bool> lubricated;
  // The pairs in range, by their index in the list (stage 3's inputs).
  std::vector<std::size_t> in_range;
  std::vector<eng::PairGeometry> geometry;  // per pair in range
  std::vector<eng::Vec3> du;                // per pair in range
};

PairSamples make_samples(std::int64_t n, std::int64_t phi100) {
  PairSamples out;
  const eng::Parameters p = densa::bench::bench_params(n, phi100, true);
  out.sim = std::make_unique<eng::Simulation>(p);
  out.sim->run_steps(100);
  const eng::ParticleStore& ps = out.sim->particles();
  const eng::PairList& pairs = out.sim->pairs();
  const eng::LeesEdwardsBox& box = out.sim->box();
  const eng::ForceCompute& forces = out.sim->forces();
  out.contact = forces.contact_model();
  const double radius_of[2] = {p.system.radius_small, p.system.radius_large};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      out.table[2 * a + b] =
          eng::pair_constants(radius_of[a], radius_of[b], forces.lubrication_model(), true);
  const std::size_t np = std::min(kWindow, pairs.size());
  out.r.resize(np);
  out.d2.resize(np);
  out.d.resize(np);
  out.inv_d.resize(np);
  out.xa.resize(np);
  out.ya.resize(np);
  out.cls.resize(np);
  out.y_image.resize(np);
  out.lubricated.resize(np);
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t i = pairs.first()[k], j = pairs.second()[k];
    const eng::PairImage img = box.minimum_image(ps.position[i], ps.position[j]);
    out.r[k] = img.r;
    out.y_image[k] = img.y_image;
    out.d2[k] = eng::norm2(img.r);
    out.cls[k] = 2 * (ps.type[i] & 1) + (ps.type[j] & 1);
    const eng::PairConstants& c = out.table[out.cls[k]];
    if (!(out.d2[k] < c.reach2)) continue;
    out.d[k] = std::sqrt(out.d2[k]);
    out.inv_d[k] = 1.0 / out.d[k];
    out.lubricated[k] =
        eng::lubrication_resistances(c, out.d[k] - c.radius_sum, out.xa[k], out.ya[k]);
    const eng::PairGeometry g = eng::pair_geometry(img.r, out.d[k], out.inv_d[k], c);
    out.in_range.push_back(k);
    out.geometry.push_back(g);
    out.du.push_back(eng::surface_velocity_difference(
        g, box.velocity_difference(ps.velocity[i], ps.velocity[j], img.y_image), ps.omega[i],
        ps.omega[j]));
  }
  return out;
}

// One system per (N, phi): packing is not what is measured.
const PairSamples& samples(const benchmark::State& state) {
  static std::map<std::pair<std::int64_t, std::int64_t>, PairSamples> cache;
  const std::pair<std::int64_t, std::int64_t> key{state.range(0), state.range(1)};
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, make_samples(key.first, key.second)).first;
  return it->second;
}

using densa::bench::sizes;

// Items processed, and the time per listed pair of the window (in seconds; printed as ns).
void count(benchmark::State& state, const PairSamples& s, std::int64_t items_per_iteration) {
  state.SetItemsProcessed(state.iterations() * items_per_iteration);
  state.counters["per_listed_pair"] = benchmark::Counter(
      static_cast<double>(s.d2.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Stage 1: the minimum image (Lees-Edwards) and the squared distance of every listed pair.
void BM_PairImages(benchmark::State& state) {
  const PairSamples& s = samples(state);
  const eng::ParticleStore& ps = s.sim->particles();
  const eng::PairList& pairs = s.sim->pairs();
  const eng::LeesEdwardsBox box = s.sim->box();
  for (auto _ : state) {
    double sum = 0.0;
    for (std::size_t k = 0; k < s.d2.size(); ++k) {
      const eng::PairImage img =
          box.minimum_image(ps.position[pairs.first()[k]], ps.position[pairs.second()[k]]);
      sum += eng::norm2(img.r) + img.y_image;
    }
    benchmark::DoNotOptimize(sum);
  }
  count(state, s, static_cast<std::int64_t>(s.d2.size()));
}
BENCHMARK(BM_PairImages)->Apply(sizes);

// Stage 2: d, 1/d and the lubrication resistances X_A, Y_A of a batch of 32 pairs, with the
// batch's logarithms two at a time, as the pass does.
void BM_PairResistances(benchmark::State& state) {
  const PairSamples& s = samples(state);
  const std::size_t np = s.d2.size();
  double d2[kBatch + 1], d[kBatch + 1], inv_d[kBatch + 1], xa[kBatch + 1], ya[kBatch + 1];
  int cls[kBatch + 1];
  bool lub_on[kBatch + 1];
  for (auto _ : state) {
    double sum = 0.0;
    for (std::size_t kb = 0; kb < np; kb += kBatch) {
      const std::size_t m = std::min(kBatch, np - kb);
      for (std::size_t q = 0; q < m; ++q) {
        d2[q] = s.d2[kb + q];
        cls[q] = s.cls[kb + q];
      }
      eng::batch_lubrication_resistances<kBatch>(s.table, d2, cls, m, d, inv_d, xa, ya, lub_on);
      for (std::size_t q = 0; q < m; ++q) sum += lub_on[q] ? xa[q] + ya[q] + inv_d[q] : d[q];
    }
    benchmark::DoNotOptimize(sum);
  }
  count(state, s, static_cast<std::int64_t>(np));
}
BENCHMARK(BM_PairResistances)->Apply(sizes);

// Stage 3, first: the normal, the gap and the lever arms of each pair in range.
void BM_PairGeometry(benchmark::State& state) {
  const PairSamples& s = samples(state);
  for (auto _ : state) {
    double sum = 0.0;
    for (std::size_t k : s.in_range) {
      const eng::PairGeometry g = eng::pair_geometry(s.r[k], s.d[k], s.inv_d[k], s.table[s.cls[k]]);
      sum += g.n.x + g.h + g.arm_i + g.arm_scale;
    }
    benchmark::DoNotOptimize(sum);
  }
  count(state, s, static_cast<std::int64_t>(s.in_range.size()));
}
BENCHMARK(BM_PairGeometry)->Apply(sizes);

// The relative velocity of the surface points, u_i - u_j (with the image's shear velocity)
// minus (l_i w_i + l_j w_j) x n, of each pair in range.
void BM_SurfaceVelocity(benchmark::State& state) {
  const PairSamples& s = samples(state);
  const eng::ParticleStore& ps = s.sim->particles();
  const eng::PairList& pairs = s.sim->pairs();
  const eng::LeesEdwardsBox box = s.sim->box();
  for (auto _ : state) {
    double sum = 0.0;
    for (std::size_t q = 0; q < s.in_range.size(); ++q) {
      const std::size_t k = s.in_range[q];
      const std::uint32_t i = pairs.first()[k], j = pairs.second()[k];
      const eng::Vec3 du = eng::surface_velocity_difference(
          s.geometry[q], box.velocity_difference(ps.velocity[i], ps.velocity[j], s.y_image[k]),
          ps.omega[i], ps.omega[j]);
      sum += du.x + du.y + du.z;
    }
    benchmark::DoNotOptimize(sum);
  }
  count(state, s, static_cast<std::int64_t>(s.in_range.size()));
}
BENCHMARK(BM_SurfaceVelocity)->Apply(sizes);

// The lubrication force (squeeze and shear) of each pair within the lubrication cutoff, from
// its resistances.
void BM_LubricationForce(benchmark::State& state) {
  const PairSamples& s = samples(state);
  std::int64_t lubricated = 0;
  for (auto _ : state) {
    double sum = 0.0;
    lubricated = 0;
    for (std::size_t q = 0; q < s.in_range.size(); ++q) {
      const std::size_t k = s.in_range[q];
      if (!s.lubricated[k]) continue;
      eng::LubricationForce f;
      eng::lubrication_force(s.geometry[q], s.du[q], s.xa[k], s.ya[k], f);
      sum += f.squeeze.x + f.shear.y;
      ++lubricated;
    }
    benchmark::DoNotOptimize(sum);
  }
  count(state, s, lubricated);
}
BENCHMARK(BM_LubricationForce)->Apply(sizes);

// The contact force of each touching pair: the spring rotated into the tangent plane, the
// Coulomb limit, the Hookean normal force. With dt = 0 the springs keep their lengths, so that
// every iteration sees the same springs (with the run's dt they would grow to the Coulomb limit
// over the iterations); the same operations run either way.
void BM_ContactForce(benchmark::State& state) {
  const PairSamples& s = samples(state);
  const std::vector<eng::Vec3>& history = s.sim->pairs().history();
  std::vector<std::size_t> touching;
  std::vector<eng::Vec3> xi;
  for (std::size_t q = 0; q < s.in_range.size(); ++q)
    if (s.geometry[q].h < 0.0) {
      touching.push_back(q);
      xi.push_back(history[s.in_range[q]]);
    }
  // dt from an escaped variable (so that it is not folded) copied into one whose address does
  // not escape: otherwise every store to a spring may alias it, and the reload of dt after each
  // one made the loop three times slower (the first version of this benchmark).
  double dt_escaped = 0.0;
  benchmark::DoNotOptimize(dt_escaped);
  const double dt = dt_escaped;
  for (auto _ : state) {
    double sum = 0.0;
    for (std::size_t c = 0; c < touching.size(); ++c) {
      const std::size_t q = touching[c];
      const eng::ContactForce f = eng::contact_force(s.contact, s.geometry[q], s.du[q], dt, xi[c]);
      sum += f.normal.x + f.tangential.y + (f.sliding ? 1.0 : 0.0);
    }
    benchmark::DoNotOptimize(sum);
  }
  count(state, s, static_cast<std::int64_t>(touching.size()));
  state.counters["touching_share"] =
      static_cast<double>(touching.size()) / static_cast<double>(s.d2.size());
}
BENCHMARK(BM_ContactForce)->Apply(sizes);

}  // namespace

namespace {

// The activity (docs/model.md, "Forces") of the system's active particles, as the per-particle pass
// asks for it each step: the run direction from each particle's clock, which draws a new direction
// only at a tumble. Each iteration is one step later (dt / tau_p = 2e-3 runs), so about one
// particle in 500 tumbles per iteration, as in the run.
void BM_RunDirection(benchmark::State& state) {
  const PairSamples& s = samples(state);
  const eng::ParticleStore& ps = s.sim->particles();
  const eng::Activity& activity = s.sim->activity();
  std::vector<std::int64_t> ids;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.active[i]) ids.push_back(ps.id[i]);
  std::vector<eng::TumbleClock> clocks(ids.size());
  std::vector<eng::Vec3> origins(ids.size());
  double runs = activity.runs_since_start(s.sim->time());
  const double step_runs = 2e-3 / 1.0;  // dt / tau_p of the benchmarked system
  for (auto _ : state) {
    double sum = 0.0;
    for (std::size_t a = 0; a < ids.size(); ++a)
      sum += activity
                 .run_direction(ids[a], runs, clocks[a], origins[a],
                                [&] {
                                  return eng::Vec3{runs, 0.0, 0.0};
                                })
                 .x;
    runs += step_runs;
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(ids.size()));
}
BENCHMARK(BM_RunDirection)->Args({1000, 56});

// A tumble: a new uniform direction on the sphere from the seed, the particle's id and its
// tumble index (counter-based, so any thread count and a restart give the same one).
void BM_TumbleDirection(benchmark::State& state) {
  const PairSamples& s = samples(state);
  const eng::Activity& activity = s.sim->activity();
  double time = s.sim->time();
  for (auto _ : state) {
    double sum = 0.0;
    for (std::int64_t id = 0; id < 1000; ++id) sum += activity.direction(id, time).x;
    time += 1.0;  // the next run of every particle
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * 1000);
}
BENCHMARK(BM_TumbleDirection)->Args({1000, 56});

}  // namespace
