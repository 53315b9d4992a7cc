// The step's health check (docs/model.md, "Dynamics"): a force that is not a number, an overlap
// beyond run.max_overlap, or a motion that is not a number stops the run with a PhysicsError
// that names the pair or particle.
#include <fmt/format.h>

#include <cmath>

#include "engine/errors.hpp"
#include "engine/simulation.hpp"

namespace densa::engine {

void Simulation::check_health(const ForceStats& s) {
  if (s.finite && s.max_overlap <= params_.run.max_overlap) return;
  // Find the offending pair for the diagnostic (serial, only on failure): the largest overlap
  // from the positions, or the first non-finite pair record. A non-finite force that no record
  // explains (without the detail the pairs keep no records; the drag, activity or an external
  // force) is reported by the first particle that has one.
  const auto& pf = forces_.pair_forces();
  const auto& p = particles_;
  std::int64_t worst = -1;
  double worst_overlap = -1.0;
  bool bad_record = false;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    if (pf.state[k] == kPairApart) continue;
    const auto i = pairs_.first()[k], j = pairs_.second()[k];
    const double ai = p.radius[i], aj = p.radius[j];
    const double d = norm(box_.minimum_image(p.position[i], p.position[j]).r);
    const double ov = (ai + aj - d) / std::min(ai, aj);
    const Vec3& f = pf.sum[k].force;
    bad_record = pf.detail && !std::isfinite(f.x + f.y + f.z);
    if (bad_record || ov > worst_overlap) {
      worst_overlap = ov;
      worst = static_cast<std::int64_t>(k);
      if (bad_record) break;
    }
  }
  std::string pair = "none";
  if (worst >= 0) {
    const auto k = static_cast<std::size_t>(worst);
    const auto i = pairs_.first()[k], j = pairs_.second()[k];
    const Vec3 ri = p.position[i], rj = p.position[j];
    pair =
        fmt::format("particles {} and {} at ({:.6g}, {:.6g}, {:.6g}) and ({:.6g}, {:.6g}, {:.6g})",
                    p.id[i], p.id[j], ri.x, ri.y, ri.z, rj.x, rj.y, rj.z);
  }
  if (!s.finite && !bad_record) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 f = p.force[i], t = p.torque[i];
      if (std::isfinite(f.x + f.y + f.z + t.x + t.y + t.z)) continue;
      const Vec3 r = p.position[i];
      throw PhysicsError(fmt::format(
          "non-finite force at step {} (strain {:.6g}) on particle {} at ({:.6g}, {:.6g}, {:.6g})",
          step_, strain(), p.id[i], r.x, r.y, r.z));
    }
  }
  if (!s.finite)
    throw PhysicsError(fmt::format("non-finite force at step {} (strain {:.6g}); worst pair: {}",
                                   step_, strain(), pair));
  throw PhysicsError(fmt::format(
      "overlap explosion at step {} (strain {:.6g}): max overlap {:.4g} a' > run.max_overlap "
      "= {:.4g}; pair: {}. Reduce run.dt or check the stiffness, unless the suspension is "
      "jammed: at a fixed rate a jammed contact network is compressed until its overlaps reach "
      "this limit (then eta_r and max_overlap grow steadily with strain in thermo.csv).",
      step_, strain(), s.max_overlap, params_.run.max_overlap, pair));
}

void Simulation::throw_non_finite_motion() const {
  const ParticleStore& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 r = p.position[i], u = p.velocity[i];
    if (std::isfinite(r.x + r.y + r.z + u.x + u.y + u.z)) continue;
    throw PhysicsError(fmt::format(
        "non-finite motion at step {} (strain {:.6g}) after the drift: particle {} at ({:.6g}, "
        "{:.6g}, {:.6g}) with velocity ({:.6g}, {:.6g}, {:.6g}), mass {:.6g}",
        step_, strain(), p.id[i], r.x, r.y, r.z, u.x, u.y, u.z, p.mass[i]));
  }
  throw PhysicsError(fmt::format("non-finite motion at step {} after the drift", step_));
}

}  // namespace densa::engine
