#include "engine/observables/stress.hpp"

#include <cmath>

namespace densa::engine {

namespace {
// sigma += scale r (x) f, component (a, b) += (scale r_a) f_b.
void add_outer(Tensor3& sigma, const Vec3& r, const Vec3& f, double scale) {
  sigma.noalias() += (scale * Eigen::Vector3d(r.x, r.y, r.z)) * Eigen::RowVector3d(f.x, f.y, f.z);
}
}  // namespace

StressParts compute_stress(const Simulation& sim) {
  StressParts s;
  const auto& p = sim.particles();
  const auto& box = sim.box();
  const auto& pairs = sim.pairs();
  const auto& pf = sim.forces().pair_forces();
  pf.require_detail();
  const double inv_v = 1.0 / box.volume();
  // Serial sums in pair order: the same for any thread count.
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (pf.state[k] == kPairApart) continue;
    const auto i = pairs.first()[k], j = pairs.second()[k];
    const Vec3 r = box.minimum_image(p.position[i], p.position[j]).r;
    if (pf.state[k] & kPairContact) {
      const ContactForce c = sim.forces().contact_forces(p, pairs, box, k);
      add_outer(s.contact, r, c.normal + c.tangential, -inv_v);
    }
    add_outer(s.hydro, r, pf.hydro[k], -inv_v);
    if (pf.state[k] & kPairRepulsion)
      add_outer(s.repulsion, r, sim.forces().repulsion_force(p, pairs, box, k), -inv_v);
  }
  double sum_a3 = 0.0;
  for (double a : p.radius) sum_a3 += a * a * a;
  const double eta = sim.params().fluid.viscosity;
  const double rate = sim.shear_rate();
  const double d = inv_v * (20.0 / 3.0) * M_PI * eta * sum_a3 * 0.5 * rate;
  s.drag(0, 1) = s.drag(1, 0) = d;
  // The swim stress: each active force with the particle's unwrapped displacement since its
  // run began (a particle whose run has not begun adds nothing).
  const auto& act = sim.activity();
  if (act.on_at(sim.time())) {
    const double runs = act.runs_since_start(sim.time());
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.active[i] || p.tumble[i].index == TumbleClock::kNoRun) continue;
      const Vec3 f =
          act.force() * (act.direction_at(p.id[i], runs, p.tumble[i]) - act.mean_direction());
      const Vec3 run = box.unwrap(p.position[i], p.image[i]) - p.run_origin[i];
      add_outer(s.active, run, f, -inv_v);
    }
  }
  return s;
}

}  // namespace densa::engine
