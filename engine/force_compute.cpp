#include "engine/force_compute.hpp"
#include "engine/parallel.hpp"

#include <omp.h>

#include <cmath>

namespace densa::engine {

ForceCompute::ForceCompute(const Parameters& p)
    : contact_{p.contact.kn, p.contact.kt, p.contact.friction},
      lubrication_{p.fluid.viscosity, p.lubrication.h_cut, p.lubrication.h_min},
      lubrication_on_(p.lubrication.enabled),
      viscosity_(p.fluid.viscosity) {}

double ForceCompute::pair_load_imbalance() const {
  double sum = 0.0, worst = 0.0;
  int used = 0;
  for (double t : thread_pair_seconds_) {
    if (t <= 0.0) continue;
    sum += t;
    worst = std::max(worst, t);
    ++used;
  }
  return used > 1 ? worst / (sum / used) - 1.0 : 0.0;
}

double ForceCompute::drag_coefficient(double radius) const {
  return 6.0 * M_PI * viscosity_ * radius;
}
double ForceCompute::rotational_drag_coefficient(double radius) const {
  return 8.0 * M_PI * viscosity_ * radius * radius * radius;
}

ForceStats ForceCompute::compute(ParticleStore& p, PairList& pairs, const LeesEdwardsBox& box,
                                 const Activity& activity, double time, double dt) {
  const double t0 = omp_get_wtime();
  const std::size_t npairs = pairs.size();
  pair_forces_.resize(npairs);
  const auto& first = pairs.first();
  const auto& second = pairs.second();
  auto& history = pairs.history();
  PairForces& out = pair_forces_;

  // Lubrication prefactors depend only on the two size classes: a 2x2 table, refreshed when
  // the pair list is rebuilt.
  if (table_build_ != pairs.builds()) {
    double radius_of[2] = {0.0, 0.0};
    for (std::size_t k = 0; k < p.size(); ++k) radius_of[p.type[k] & 1] = p.radius[k];
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        const double ra = radius_of[a] > 0 ? radius_of[a] : 1.0;
        const double rb = radius_of[b] > 0 ? radius_of[b] : 1.0;
        squeeze_pref_[a][b] = lubrication_squeeze_prefactor(viscosity_, ra, rb);
        shear_pref_[a][b] = lubrication_shear_prefactor(viscosity_, ra, rb);
      }
    table_build_ = pairs.builds();
  }
  const auto& squeeze_pref = squeeze_pref_;
  const auto& shear_pref = shear_pref_;

  double max_overlap = 0.0;
  bool finite = true;
  const double reach_extra = lubrication_on_ ? lubrication_.h_cut : 0.0;

  // ---- pair pass -------------------------------------------------------------------------
  if (thread_pair_seconds_.size() < static_cast<std::size_t>(omp_get_max_threads()))
    thread_pair_seconds_.resize(static_cast<std::size_t>(omp_get_max_threads()), 0.0);
#pragma omp parallel reduction(max : max_overlap) reduction(&& : finite) if (npairs >= kParallelThreshold)
  {
    const double busy_from = omp_get_wtime();
#pragma omp for schedule(static) nowait
    for (std::size_t k = 0; k < npairs; ++k) {
      const std::uint32_t i = first[k], j = second[k];
      const double ai = p.radius[i], aj = p.radius[j];
      // Minimum image, inlined fast path of LeesEdwardsBox::minimum_image.
      const PairImage img = box.minimum_image(p.position[i], p.position[j]);
      const double d2 = norm2(img.r);
      const double a_min = ai < aj ? ai : aj;
      const double reach = ai + aj + reach_extra * a_min;
      if (d2 >= reach * reach) {
        // Apart: only the state is written; every reader skips apart pairs.
        out.state[k] = kPairApart;
        Vec3& xi = history[k];
        if (xi.x != 0.0 || xi.y != 0.0 || xi.z != 0.0) xi = Vec3{};
        continue;
      }
      const PairGeometry g = pair_geometry(img.r, ai, aj);
      const Vec3 du_lin = box.velocity_difference(p.velocity[i], p.velocity[j], img.y_image);
      const Vec3 du = surface_velocity_difference(g, du_lin, p.omega[i], p.omega[j]);
      Vec3 f_contact{}, f_hydro{}, f_tangential{};
      std::uint8_t state = kPairApart;
      double fn = 0.0, ft = 0.0;
      if (lubrication_on_) {
        LubricationForce lub;
        const int ti = p.type[i] & 1, tj = p.type[j] & 1;
        if (lubrication_force(lubrication_, g, du, squeeze_pref[ti][tj], shear_pref[ti][tj], lub)) {
          f_hydro = lub.squeeze + lub.shear;
          f_tangential = lub.shear;
          state = kPairLubrication;
        }
      }
      if (g.h < 0.0) {
        const ContactForce c = contact_force(contact_, g, du, dt, history[k]);
        f_contact = c.normal + c.tangential;
        f_tangential += c.tangential;
        fn = contact_.kn * (-g.h);
        ft = norm(c.tangential);
        state = static_cast<std::uint8_t>(kPairContact | (c.sliding ? kPairSliding : 0));
        const double ov = -g.h / g.a_min;
        if (ov > max_overlap) max_overlap = ov;
      } else {
        history[k] = Vec3{};  // the contact broke (or never formed): erase the spring
      }
      // T_i = -l_i n x F_t = a_i * (-(d/(a_i+a_j)) n x F_t)
      out.torque_unit[k] = (-(g.d / (ai + aj))) * cross(g.n, f_tangential);
      out.contact[k] = f_contact;
      out.hydro[k] = f_hydro;
      out.normal[k] = fn;
      out.tangential[k] = ft;
      out.state[k] = state;
      finite = finite && std::isfinite(d2) && std::isfinite(f_hydro.x + f_hydro.y + f_hydro.z);
    }
    thread_pair_seconds_[static_cast<std::size_t>(omp_get_thread_num())] +=
        omp_get_wtime() - busy_from;
  }
  const double t1 = omp_get_wtime();

  // ---- particle pass: own pairs in fixed order, then one-body forces ------------------------
  const auto& start = pairs.incident_start();
  const auto& incident = pairs.incident();
  const bool active_on = activity.on_at(time);
  const double fa = activity.force();
  const Vec3 vorticity = box.flow_vorticity();
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) reduction(&& : finite) if (n >= kParallelThreshold)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 f{}, t{};
    for (std::uint32_t e = start[i]; e < start[i + 1]; ++e) {
      const std::uint32_t entry = incident[e];
      const std::uint32_t k = entry >> 1;
      if (out.state[k] == kPairApart) continue;
      const Vec3 fk = out.contact[k] + out.hydro[k];
      if (entry & 1U) {
        f -= fk;
      } else {
        f += fk;
      }
      t += out.torque_unit[k];
    }
    const double a = p.radius[i];
    t *= a;
    // Stokes drag F = 6 pi eta a (U(r) - u), T = 8 pi eta a^3 (Omega - w)  (SPEC §1 item 1)
    f += drag_coefficient(a) * (box.flow_velocity(p.position[i]) - p.velocity[i]);
    t += rotational_drag_coefficient(a) * (vorticity - p.omega[i]);
    // Activity F_a e_i (SPEC §1 item 4)
    if (active_on && p.active[i]) f += fa * activity.direction_cached(p.id[i], time);
    f += p.external_force[i];
    p.force[i] = f;
    p.torque[i] = t;
    finite = finite && std::isfinite(f.x + f.y + f.z + t.x + t.y + t.z);
  }
  const double t2 = omp_get_wtime();
  pair_seconds += t1 - t0;
  reduce_seconds += t2 - t1;

  ForceStats stats;
  stats.max_overlap = max_overlap;
  stats.finite = finite;
  return stats;
}

}  // namespace densa::engine
