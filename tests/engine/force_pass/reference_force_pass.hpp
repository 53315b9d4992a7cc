// A naive reference of the whole force pass (docs/model.md "Particles and flow" and "Forces"):
// every pair of the N particles in plain loops, the nearest of the Lees–Edwards images found by
// trying them all, and the formulas written out here from docs/model.md in scalar form. It calls
// none of the engine's kernels, images, pair list or constants tables; the one thing it takes
// from the engine is the run-and-tumble direction e_i = Activity::direction(id, t), the stateless
// definition of the random draw (the engine's pass reads it through its per-particle cache).
// O(N^2): for tests of a few hundred particles.
#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "engine/parameters.hpp"
#include "engine/physics/activity.hpp"
#include "engine/state/particle_store.hpp"
#include "engine/vec3.hpp"

namespace densa::testing_support {

using engine::Vec3;

// The tangential springs by the pair's ids (lower, higher), each oriented as for i = the lower
// id, j = the higher: n = (r_i - r_j)/|r_i - r_j| and du = u_i - u_j - ... (an engine pair listed
// the other way round holds minus this).
using SpringKey = std::pair<std::int64_t, std::int64_t>;
using Springs = std::map<SpringKey, Vec3>;

struct ReferencePass {
  std::vector<Vec3> force, torque;  // by index in the store
  // The scale of the rounding of each result: per particle (per spring), the sum over its terms
  // of how much each changes when its inputs change by their own relative rounding, in units of
  // that relative change: a position by L (it lies in [0, L), its image L further), a velocity
  // by |u_i| + |u_j| + |image velocity| + l_i |w_i| + l_j |w_j| (du is a small difference of
  // larger terms wherever two particles move together), a gap h by L, n by L/d. Two codes that
  // compute the same formulas in another order differ by a few times 1e-16 of it, whatever the
  // cancellations.
  std::vector<double> force_scale, torque_scale;
  Springs springs;  // after the pass: the pairs in contact, with their spring
  std::map<SpringKey, double> spring_scale;
  // What the state exercised.
  int contacts = 0, sliding = 0, unequal_contacts = 0;
  int lubricated = 0, lubricated_at_floor = 0;         // h <= h_cut a'; h <= h_min a' among them
  int contacts_across_y = 0, lubricated_across_y = 0;  // through the sheared boundary
  int active = 0;
  int repelled = 0, repelled_beyond_lubrication = 0;  // h < h_R; and h > h_cut a' among them
};

// The forces and torques on every particle of `s` in a Lees–Edwards box of side L at time t
// (offset = rate t L mod L), with the springs `before` (the pass updates them over dt).
// One function on purpose (144 lines): it reads top to bottom as docs/model.md's formulas, with no
// steps of its own that could come to mirror the engine's.
inline ReferencePass reference_force_pass(const engine::Parameters& p,
                                          const engine::ParticleStore& s, double L, double t,
                                          double dt, const Springs& before,
                                          const engine::Activity& activity) {
  const std::size_t n = s.size();
  const double rate = p.shear.rate, eta = p.fluid.viscosity;
  const double kn = p.contact.kn, kt = p.contact.kt, mu = p.contact.friction;
  const double h_cut = p.lubrication.h_cut, h_min = p.lubrication.h_min;
  const bool lubrication = p.lubrication.enabled;
  // The double-layer repulsion: F_R0 a_i a_j / ((a_i + a_j) a_s) e^(-h/lambda) n up to
  // h_R = cutoff lambda, constant at contact value in an overlap; a_s the small radius.
  const double f_r0 = p.repulsion.force, lambda = p.repulsion.length;
  const double h_r = p.repulsion.cutoff * lambda, a_s = p.system.radius_small;
  double offset = std::fmod(rate * t * L, L);
  if (offset < 0) offset += L;

  ReferencePass out;
  out.force.assign(n, Vec3{});
  out.torque.assign(n, Vec3{});
  out.force_scale.assign(n, 0.0);
  out.torque_scale.assign(n, 0.0);
  auto add_force = [&](std::size_t i, const Vec3& f, double scale) {
    out.force[i] += f;
    out.force_scale[i] += scale;
  };
  auto add_torque = [&](std::size_t i, const Vec3& tq, double scale) {
    out.torque[i] += tq;
    out.torque_scale[i] += scale;
  };

  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (s.id[i] >= s.id[j]) continue;  // each pair once, i the lower id
      const double ai = s.radius[i], aj = s.radius[j];
      const double a_min = std::min(ai, aj);
      // The nearest image of j: shifted by (kx L + ky offset, ky L, kz L), moving with
      // + ky rate L in x (the image above, ky = 1, is displaced by +offset and moves with +rate L).
      Vec3 r{};
      int y_image = 0;
      double d2 = 1e300;
      for (int ky = -1; ky <= 1; ++ky)
        for (int kx = -2; kx <= 2; ++kx)
          for (int kz = -1; kz <= 1; ++kz) {
            const Vec3 image = s.position[j] + Vec3{kx * L + ky * offset, ky * L, kz * L};
            const Vec3 rij = s.position[i] - image;
            if (norm2(rij) < d2) {
              d2 = norm2(rij);
              r = rij;
              y_image = ky;
            }
          }
      const double d = std::sqrt(d2);
      const double h = d - ai - aj;
      const bool touching = h < 0.0;
      const bool lubricated = lubrication && h <= h_cut * a_min;
      const bool repelled = f_r0 > 0.0 && h < h_r;
      if (!touching && !lubricated && !repelled) continue;
      const Vec3 nv = (1.0 / d) * r;
      // Lever arms l_i = a_i d/(a_i + a_j), l_j = a_j d/(a_i + a_j) (docs/model.md "The lever
      // arms"), and the surface velocity difference du = u_i - u_j - (l_i w_i + l_j w_j) x n.
      const double li = ai * d / (ai + aj), lj = aj * d / (ai + aj);
      const Vec3 uj = s.velocity[j] + Vec3{y_image * rate * L, 0, 0};
      const Vec3 du = s.velocity[i] - uj - cross(li * s.omega[i] + lj * s.omega[j], nv);
      const double du_n = dot(du, nv);
      const Vec3 du_t = du - du_n * nv;
      const double speeds = norm(s.velocity[i]) + norm(s.velocity[j]) +
                            std::abs(y_image * rate * L) + li * norm(s.omega[i]) +
                            lj * norm(s.omega[j]);
      const double turn = 1.0 + L / d;  // a velocity term's scale: its size and n's rounding

      Vec3 f_on_i{}, f_tangential{};
      double f_scale = 0.0, ft_scale = 0.0;  // of the force on i and of its tangential part
      if (lubricated) {
        // X_A = 6 pi eta a_i^2 a_j^2 / ((a_i + a_j)^2 h), Y_A = 6 pi eta a_i 4 beta (2 + beta +
        // 2 beta^2) / (15 (1 + beta)^3) ln(a'/h), beta = a_j/a_i, with h <- max(h, h_min a').
        const double hr = std::max(h, h_min * a_min);
        const double beta = aj / ai;
        const double xa = 6.0 * M_PI * eta * ai * ai * aj * aj / ((ai + aj) * (ai + aj) * hr);
        const double ya = 6.0 * M_PI * eta * ai * 4.0 * beta * (2.0 + beta + 2.0 * beta * beta) /
                          (15.0 * std::pow(1.0 + beta, 3)) * std::log(a_min / hr);
        const Vec3 squeeze = (-xa * du_n) * nv;
        const Vec3 shear = -ya * du_t;
        f_on_i += squeeze + shear;
        f_tangential += shear;
        const bool in_gap = h > h_min * a_min;  // X_A and Y_A depend on h
        const double sq_scale = xa * speeds * turn + (in_gap ? norm(squeeze) * L / hr : 0.0);
        const double sh_scale =
            ya * speeds * turn + (in_gap ? norm(shear) * L / (hr * std::log(a_min / hr)) : 0.0);
        f_scale += sq_scale + sh_scale;
        ft_scale += sh_scale;
        ++out.lubricated;
        if (h <= h_min * a_min) ++out.lubricated_at_floor;
        if (y_image != 0) ++out.lubricated_across_y;
      }
      if (touching) {
        // F_n = k_n delta n; the spring, turned into the new tangent plane with its length,
        // grows by du_t dt; Coulomb: |k_t xi| <= mu_p k_n delta, else rescaled onto the limit.
        const double delta = -h;
        const auto found = before.find({s.id[i], s.id[j]});
        const Vec3 xi_before = found == before.end() ? Vec3{} : found->second;
        Vec3 xi = xi_before;
        const Vec3 in_plane = xi - dot(xi, nv) * nv;
        if (norm(in_plane) > 0.0) xi = (norm(xi) / norm(in_plane)) * in_plane;
        xi += dt * du_t;
        const double limit = mu * kn * delta;
        bool slides = false;
        if (kt * norm(xi) > limit) {
          xi = (limit / (kt * norm(xi))) * xi;
          slides = true;
        }
        if (mu <= 0.0) xi = Vec3{};
        const Vec3 f_t = -kt * xi;
        f_on_i += kn * delta * nv + f_t;
        f_tangential += f_t;
        out.springs[{s.id[i], s.id[j]}] = xi;
        const double xi_scale =
            (norm(xi_before) + dt * speeds) * turn + (slides ? mu * kn * L / kt : 0.0);
        out.spring_scale[{s.id[i], s.id[j]}] = xi_scale;
        f_scale += kn * (L + delta * L / d) + kt * xi_scale;
        ft_scale += kt * xi_scale;
        ++out.contacts;
        if (slides) ++out.sliding;
        if (ai != aj) ++out.unequal_contacts;
        if (y_image != 0) ++out.contacts_across_y;
      }
      if (repelled) {
        const double amplitude = f_r0 * ai * aj / ((ai + aj) * a_s);
        const double f = h > 0.0 ? amplitude * std::exp(-h / lambda) : amplitude;
        f_on_i += f * nv;
        f_scale += f * (1.0 + L / d) + (h > 0.0 ? f * L / lambda : 0.0);
        ++out.repelled;
        if (!lubricated && !touching) ++out.repelled_beyond_lubrication;
      }
      // F on i, -F on j; torques T_i = -l_i n x F_t, T_j = -l_j n x F_t.
      add_force(i, f_on_i, f_scale);
      add_force(j, -f_on_i, f_scale);
      const double ft = norm(f_tangential);
      add_torque(i, -li * cross(nv, f_tangential), li * (ft_scale + ft * turn));
      add_torque(j, -lj * cross(nv, f_tangential), lj * (ft_scale + ft * turn));
    }

  // One-body forces: Stokes drag F = 6 pi eta a (U(r) - u), U = rate y x; T = 8 pi eta a^3
  // (Omega - w), Omega = -rate/2 z; activity F_a e_i from the activity's start; the external
  // force.
  const double start = rate > 0.0 ? p.active.start_strain / rate : p.active.start_strain;
  const bool active_on = p.active.force > 0.0 && p.active.fraction > 0.0 && t >= start;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = s.radius[i];
    const double drag = 6.0 * M_PI * eta * a, spin_drag = 8.0 * M_PI * eta * a * a * a;
    add_force(i, drag * (Vec3{rate * s.position[i].y, 0, 0} - s.velocity[i]),
              drag * (rate * L + norm(s.velocity[i])));
    add_torque(i, spin_drag * (Vec3{0, 0, -0.5 * rate} - s.omega[i]),
               spin_drag * (rate + norm(s.omega[i])));
    if (active_on && s.active[i]) {
      add_force(i, p.active.force * activity.direction(s.id[i], t), p.active.force);
      ++out.active;
    }
    add_force(i, s.external_force[i], norm(s.external_force[i]));
  }
  return out;
}

}  // namespace densa::testing_support
