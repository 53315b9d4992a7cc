#include "engine/state/packing.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <fmt/format.h>

#include "engine/errors.hpp"
#include "engine/neighbors/cell_list.hpp"
#include "engine/neighbors/pair_list.hpp"
#include "engine/parallel/parallel.hpp"

namespace densa::engine {

double box_length_for(const SystemParams& s) {
  const auto n_small =
      static_cast<double>(std::llround(s.fraction_small * static_cast<double>(s.n)));
  const double n_large = static_cast<double>(s.n) - n_small;
  const double vs = kSphereVolumeFactor * std::pow(s.radius_small, 3);
  const double vl = kSphereVolumeFactor * std::pow(s.radius_large, 3);
  return std::cbrt((n_small * vs + n_large * vl) / s.phi);
}

namespace {

// FIRE minimisation (Bitzek et al., PRL 97, 170201, 2006) of E = sum_pairs delta^2 / 2 at fixed
// radii, until max delta/a' < tolerance. Serial sums: the packing is the same for any thread
// count.
struct OverlapRelaxer {
  ParticleStore& p;
  const LeesEdwardsBox& box;
  PairList list;
  PairCutoff cutoff{0.0, 0.0};
  std::vector<Vec3> v, f;
  double max_radius = 0.0;
  int iterations = 0;

  std::vector<Vec3> pair_force;  // on the first particle of each pair

  // Pair pass in parallel over pairs, then each particle sums its own pairs in pair order:
  // the same result for any thread count.
  double forces() {
    const auto& a = list.first();
    const auto& b = list.second();
    const std::size_t np = list.size(), n = p.size();
    pair_force.resize(np);
    double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst) if (np >= kParallelThreshold)
    for (std::size_t k = 0; k < np; ++k) {
      const std::uint32_t i = a[k], j = b[k];
      const Vec3 r = box.minimum_image(p.position[i], p.position[j]).r;
      const double d = norm(r);
      const double delta = p.radius[i] + p.radius[j] - d;
      if (delta <= 0.0 || d == 0.0) {
        pair_force[k] = Vec3{};
        continue;
      }
      pair_force[k] = (delta / d) * r;
      worst = std::max(worst, delta / std::min(p.radius[i], p.radius[j]));
    }
    const auto& start = list.incident_start();
    const auto& incident = list.incident();
#pragma omp parallel for schedule(static) if (n >= kParallelThreshold)
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 fi{};
      for (std::uint32_t e = start[i]; e < start[i + 1]; ++e) {
        const std::uint32_t entry = incident[e];
        if (entry & 1U) {
          fi -= pair_force[entry >> 1];
        } else {
          fi += pair_force[entry >> 1];
        }
      }
      f[i] = fi;
    }
    return worst;
  }

  void rebuild() {
    for (auto& d : p.displacement) d = Vec3{};
    list.build(p, box, cutoff, max_radius);
  }

  bool needs_rebuild() const {
    double m = 0.0;
    for (const auto& d : p.displacement) m = std::max(m, norm2(d));
    return 2.0 * std::sqrt(m) > cutoff.skin;
  }

  double relax(double tolerance, int max_iterations) {
    const std::size_t n = p.size();
    v.assign(n, Vec3{});
    f.assign(n, Vec3{});
    double dt = 0.1, alpha = 0.1;
    const double dt_max = 0.5;
    int positive = 0;
    rebuild();
    double worst = forces();
    for (int it = 0; it < max_iterations && worst > tolerance; ++it, ++iterations) {
      double power = 0.0, vnorm = 0.0, fnorm = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        power += dot(f[i], v[i]);
        vnorm += norm2(v[i]);
        fnorm += norm2(f[i]);
      }
      vnorm = std::sqrt(vnorm);
      fnorm = std::sqrt(fnorm);
      if (power > 0.0) {
        const double mix = fnorm > 0.0 ? alpha * vnorm / fnorm : 0.0;
        for (std::size_t i = 0; i < n; ++i) v[i] = (1.0 - alpha) * v[i] + mix * f[i];
        if (++positive > 5) {
          dt = std::min(dt * 1.1, dt_max);
          alpha *= 0.99;
        }
      } else {
        positive = 0;
        dt *= 0.5;
        alpha = 0.1;
        std::fill(v.begin(), v.end(), Vec3{});
      }
#pragma omp parallel for schedule(static) if (n >= kParallelThreshold)
      for (std::size_t i = 0; i < n; ++i) {
        v[i] += dt * f[i];
        Vec3 step = dt * v[i];
        // Never move more than a tenth of the skin in one iteration.
        const double s2 = norm2(step), cap = 0.1 * cutoff.skin;
        if (s2 > cap * cap) step *= cap / std::sqrt(s2);
        p.position[i] += step;
        p.displacement[i] += step;
        Vec3 dummy{};
        box.wrap(p.position[i], dummy);
      }
      if (needs_rebuild()) rebuild();
      worst = forces();
    }
    return worst;
  }
};

}  // namespace

PackingResult make_packing(const SystemParams& s, ParticleStore& store, double tolerance) {
  if (s.n <= 0) throw InputError("system.n must be positive");
  if (!(s.phi > 0.0) || s.phi >= 0.74)
    throw InputError("system.phi must be in (0, 0.74): a sphere packing cannot be denser");
  if (s.phi > max_packing_phi)
    throw InputError(fmt::format(
        "system.phi = {} is above {}, the densest volume fraction at which the initial packing "
        "brings the overlaps below {} a' (docs/model.md, \"Dynamics\"; random close packing of "
        "spheres is near 0.64)",
        s.phi, max_packing_phi, tolerance));
  const auto n = static_cast<std::size_t>(s.n);
  const double L = box_length_for(s);
  const LeesEdwardsBox box(L, 0.0);
  store.resize(n);
  const auto n_small =
      static_cast<std::size_t>(std::llround(s.fraction_small * static_cast<double>(n)));
  std::mt19937_64 rng(static_cast<std::uint64_t>(s.seed) * 0x9e3779b97f4a7c15ULL + 12345);
  std::uniform_real_distribution<double> uni(0.0, L);
  std::vector<double> full_radius(n);
  for (std::size_t i = 0; i < n; ++i) {
    store.id[i] = static_cast<std::int64_t>(i);
    store.type[i] = i < n_small ? 0 : 1;
    full_radius[i] = i < n_small ? s.radius_small : s.radius_large;
    const double x = uni(rng), y = uni(rng), z = uni(rng);
    store.position[i] = {x, y, z};
    store.velocity[i] = store.omega[i] = store.force[i] = store.torque[i] = Vec3{};
    store.displacement[i] = Vec3{};
    store.active[i] = 0;
  }

  OverlapRelaxer relaxer{store, box, {}, {}, {}, {}, 0.0, 0, {}};
  const double a_max = std::max(s.radius_small, s.radius_large);
  relaxer.cutoff = PairCutoff{0.0, 0.3 * std::min(s.radius_small, s.radius_large)};
  // Grow the volume fraction linearly from phi0 to phi in stages.
  const double phi0 = std::min(s.phi, 0.2);
  const int stages = s.phi <= 0.3 ? 1 : 10;
  double worst = 0.0;
  for (int stage = 1; stage <= stages; ++stage) {
    const double phi_stage = phi0 + (s.phi - phi0) * stage / stages;
    const double scale = std::cbrt(phi_stage / s.phi);
    // Spheres near in space near in memory (x-major cells), as the step loop does: random
    // centres in random order made every pair a cache miss (4-5 minutes at N = 10^6).
    {
      CellList cells;
      cells.build(store.position, box, 2.0 * a_max);
      const std::vector<std::uint32_t> order = cells.sorted();
      store.permute(order);
      relaxer.list.remap(order);
      std::vector<double> permuted(n);
      for (std::size_t i = 0; i < n; ++i) permuted[i] = full_radius[order[i]];
      full_radius.swap(permuted);
    }
    for (std::size_t i = 0; i < n; ++i) store.radius[i] = scale * full_radius[i];
    relaxer.max_radius = scale * a_max;
    const bool last = stage == stages;
    worst = relaxer.relax(last ? tolerance : 10.0 * tolerance, last ? 20000 : 2000);
  }
  // A packing that jams before the tolerance (it then stays where it is: ten times the
  // iterations leave its overlap unchanged, docs/model.md) is refused, so that every run starts
  // with max overlap <= tolerance.
  if (!(worst <= tolerance))
    throw InputError(fmt::format(
        "system.phi = {}, system.seed = {}, system.n = {}: the initial packing jammed with "
        "overlaps of {:.2g} a' (a run starts below {} a'); lower system.phi, or try another "
        "system.seed",
        s.phi, s.seed, s.n, worst, tolerance));

  for (std::size_t i = 0; i < n; ++i) {
    const double a = full_radius[i];
    store.radius[i] = a;
    store.mass[i] = sphere_mass(s.density, a);
    store.inertia[i] = sphere_inertia(store.mass[i], a);
    store.displacement[i] = Vec3{};
  }
  return {L, worst, relaxer.iterations};
}

}  // namespace densa::engine
