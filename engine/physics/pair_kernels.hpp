// The pair physics as pure kernels over parameter structs (as LAMMPS' granular sub-models,
// HOOMD evaluators). The loop over pairs lives once, in engine/force_pass/pair_pass.cpp.
//
// Geometry for a pair (docs/model.md, "Forces"): n = (r_i - r_j)/|r_i - r_j| points from j to i,
// h = |r_ij| - a_i - a_j, a' = min(a_i, a_j). The relative velocity of the surface points is
//   du = u_i - u_j - (l_i w_i + l_j w_j) x n,
// with lever arms l_i = a_i d/(a_i+a_j), l_j = a_j d/(a_i+a_j) (d = |r_ij|, l_i + l_j = d).
// At contact (d = a_i + a_j) these are the radii a_i, a_j; for d != a_i + a_j they put
// both surface points at the same point of the centre line, which makes du exactly zero for a
// rigid rotation of the pair (objectivity) and makes the pair torques conserve angular momentum
// (docs/model.md, "The lever arms l_i, l_j").
// Torques from a tangential force F_t acting on i: T_i = -l_i n x F_t, T_j = -l_j n x F_t.
#pragma once

#include <cmath>

#include "engine/physics/batch_log.hpp"
#include "engine/physics/repulsion.hpp"
#include "engine/vec3.hpp"

namespace densa::engine {

// ---- Lubrication model (docs/model.md, "Forces") ------------------------------------------
struct LubricationModel {
  double viscosity = 0.1;
  double h_cut = 0.5;   // in units of a'
  double h_min = 1e-3;  // in units of a'
};

// Shear resistance prefactor 6 pi eta a_i * 4 beta (2 + beta + 2 beta^2) / (15 (1 + beta)^3),
// beta = a_j / a_i (symmetric in i, j); multiplied by ln(a'/h) in the kernel.
inline double lubrication_shear_prefactor(double viscosity, double ai, double aj) {
  const double beta = aj / ai;
  const double opb = 1.0 + beta;
  return 6.0 * M_PI * viscosity * ai * 4.0 * beta * (2.0 + beta + 2.0 * beta * beta) /
         (15.0 * opb * opb * opb);
}

// Squeeze prefactor 6 pi eta a_i^2 a_j^2 / (a_i + a_j)^2, divided by h in the kernel.
inline double lubrication_squeeze_prefactor(double viscosity, double ai, double aj) {
  const double s = ai + aj;
  return 6.0 * M_PI * viscosity * ai * ai * aj * aj / (s * s);
}

// Everything about a pair that depends only on its two radii, computed once per pair of size
// classes (engine/force_pass/force_compute.cpp keeps the 2x2 table), so that the pair loop does no
// division by a radius and no logarithm for touching pairs.
struct PairConstants {
  double radius_sum = 2.0;      // a_i + a_j
  double inv_radius_sum = 0.5;  // 1 / (a_i + a_j)
  double share_i = 0.5;         // a_i / (a_i + a_j): l_i = share_i d
  double share_j = 0.5;
  double a_min = 1.0;                // a'
  double reach2 = 4.0;               // squared centre distance below which the pair interacts
  double lub_gap_cut = 0.5;          // h_cut a'
  double lub_gap_floor = 1e-3;       // h_min a'
  double squeeze_prefactor = 0.0;    // X_A h
  double shear_prefactor = 0.0;      // Y_A / ln(a'/h)
  double squeeze_at_floor = 0.0;     // X_A at h = h_min a'
  double shear_at_floor = 0.0;       // Y_A at h = h_min a'
  double repulsion_amplitude = 0.0;  // F_R0 a_i a_j / ((a_i + a_j) a_s) (0: off)
  double repulsion_gap = 0.0;        // h_R
};

// Y_A = shear_prefactor ln(a'/h) from the logarithm ln(a'/h).
inline double shear_resistance_from_log(const PairConstants& c, double log_a_over_h) {
  return c.shear_prefactor * log_a_over_h;
}

// reach = a_i + a_j + max(h_cut a' with lubrication, h_R with the repulsion): a_i + a_j
// (contact only) with neither.
inline PairConstants pair_constants(double ai, double aj, const LubricationModel& m,
                                    bool lubrication = true,
                                    const RepulsionModel& repulsion = RepulsionModel{}) {
  PairConstants c;
  c.radius_sum = ai + aj;
  c.inv_radius_sum = 1.0 / c.radius_sum;
  c.share_i = ai / c.radius_sum;
  c.share_j = aj / c.radius_sum;
  c.a_min = ai < aj ? ai : aj;
  const double lub_reach = lubrication ? m.h_cut * c.a_min : 0.0;
  const double rep_reach = repulsion_reach(repulsion);
  const double reach = c.radius_sum + (rep_reach > lub_reach ? rep_reach : lub_reach);
  c.reach2 = reach * reach;
  c.lub_gap_cut = m.h_cut * c.a_min;
  c.lub_gap_floor = m.h_min * c.a_min;
  c.squeeze_prefactor = lubrication_squeeze_prefactor(m.viscosity, ai, aj);
  c.shear_prefactor = lubrication_shear_prefactor(m.viscosity, ai, aj);
  c.squeeze_at_floor = c.squeeze_prefactor / c.lub_gap_floor;
  // (std::log: a constant of the table, the same for the one-pair and the batched kernels)
  c.shear_at_floor = shear_resistance_from_log(c, std::log(c.a_min / c.lub_gap_floor));
  if (repulsion.on()) {
    c.repulsion_amplitude = repulsion_amplitude(repulsion, ai, aj);
    c.repulsion_gap = repulsion.gap_cut();
  }
  return c;
}

struct PairGeometry {
  Vec3 n;          // unit normal, from j to i
  double d = 0.0;  // centre distance
  double h = 0.0;  // surface gap (negative: overlap)
  double a_min = 0.0;
  double arm_i = 0.0, arm_j = 0.0;  // lever arms l_i, l_j
  double arm_scale = 0.0;           // d / (a_i + a_j): l_i = a_i arm_scale
};

// The geometry from d = |r_ij| and 1/d computed beforehand (the pair loop takes the square
// roots and divisions of a batch of pairs together, off each pair's critical path).
inline PairGeometry pair_geometry(const Vec3& r_ij, double d, double inv_d,
                                  const PairConstants& c) {
  PairGeometry g;
  g.d = d;
  g.n = inv_d * r_ij;
  g.h = g.d - c.radius_sum;
  g.a_min = c.a_min;
  g.arm_scale = g.d * c.inv_radius_sum;
  g.arm_i = g.d * c.share_i;
  g.arm_j = g.d * c.share_j;
  return g;
}

// d2 = |r_ij|^2 known.
inline PairGeometry pair_geometry(const Vec3& r_ij, double d2, const PairConstants& c) {
  const double d = std::sqrt(d2);
  return pair_geometry(r_ij, d, 1.0 / d, c);
}

inline PairGeometry pair_geometry(const Vec3& r_ij, double ai, double aj) {
  return pair_geometry(r_ij, norm2(r_ij), pair_constants(ai, aj, LubricationModel{}));
}

// du = u_i - u_j - (l_i w_i + l_j w_j) x n   (du_lin = u_i - u_j, image velocity included).
inline Vec3 surface_velocity_difference(const PairGeometry& g, const Vec3& du_lin, const Vec3& wi,
                                        const Vec3& wj) {
  return du_lin - cross(g.arm_i * wi + g.arm_j * wj, g.n);
}

// ---- Lubrication (docs/model.md, "Forces") ------------------------------------------------
struct LubricationForce {
  Vec3 squeeze;  // on i
  Vec3 shear;    // on i (tangential: makes the torques)
};

// Where a gap h lies for lubrication: beyond the cutoff h_cut a', below the floor h_min a'
// (the resistances take their values at the floor), or in between.
enum class LubricationRegime { none, floor, gap };

// The resistances at gap h, X_A = squeeze_prefactor / h and Y_A = shear_prefactor ln(a'/h)
// with h <- max(h, h_min a'), in two steps, so that a loop can take the logarithms of a batch
// together: this sets xa, and ya at the floor; in the gap, Y_A = shear_resistance_from_log of
// ln(log_arg). The pair loop runs the batched twins of these three functions,
// engine/physics/pair_kernels_batch.hpp, which give the same bits
// (tests/engine/physics/pair_kernels_batch_test.cpp): a change here is made there too.
inline LubricationRegime lubrication_regime(const PairConstants& c, double h, double& xa,
                                            double& ya, double& log_arg) {
  if (h > c.lub_gap_cut) return LubricationRegime::none;
  if (h > c.lub_gap_floor) {
    const double inv_h = 1.0 / h;
    xa = c.squeeze_prefactor * inv_h;
    log_arg = c.a_min * inv_h;
    return LubricationRegime::gap;
  }
  xa = c.squeeze_at_floor;
  ya = c.shear_at_floor;
  return LubricationRegime::floor;
}

// Both steps for one pair; false (no lubrication) for h > h_cut a'. The logarithm is the
// batched loop's (log_as_batch, engine/physics/batch_log.hpp).
inline bool lubrication_resistances(const PairConstants& c, double h, double& xa, double& ya) {
  double log_arg = 1.0;
  const LubricationRegime regime = lubrication_regime(c, h, xa, ya, log_arg);
  if (regime == LubricationRegime::gap) ya = shear_resistance_from_log(c, log_as_batch(log_arg));
  return regime != LubricationRegime::none;
}

// F_sq = -X_A (du.n) n, F_sh = -Y_A (du - (du.n) n), for resistances already known.
inline void lubrication_force(const PairGeometry& g, const Vec3& du, double xa, double ya,
                              LubricationForce& out) {
  const double un = dot(du, g.n);
  const Vec3 ut = du - un * g.n;
  out.squeeze = (-xa * un) * g.n;
  out.shear = -ya * ut;
}

inline bool lubrication_force(const PairConstants& c, const PairGeometry& g, const Vec3& du,
                              LubricationForce& out) {
  double xa = 0.0, ya = 0.0;
  if (!lubrication_resistances(c, g.h, xa, ya)) return false;
  lubrication_force(g, du, xa, ya, out);
  return true;
}

// ---- Contact (docs/model.md, "Forces") ----------------------------------------------------
struct ContactModel {
  double kn = 1e4;
  double kt = 1e4;
  double friction = 1.0;       // mu_p
  double critical_load = 0.0;  // F_CL of the critical load model; 0: constant friction
};

struct ContactForce {
  Vec3 normal;      // k_n delta n, on i
  Vec3 tangential;  // -k_t xi, on i
  bool sliding = false;
  bool below_critical_load = false;  // k_n delta <= F_CL: frictionless (critical load model)
};

// The normal force's magnitude k_n delta, delta = -h the overlap (docs/model.md, "Forces"): the
// pair loop's contact force, its Coulomb limit and the frames' `fn` (io/frame_builder.cpp).
inline double normal_force_magnitude(const ContactModel& m, double h) { return m.kn * (-h); }

// The forces of a contact with spring xi (already updated for this step): F_n = k_n delta n,
// F_t = -k_t xi. The pair loop and the readers of the contact network (stress, frames) both
// call it, so the force a frame shows is the force the step applied, to the bit.
inline ContactForce spring_forces(const ContactModel& m, const PairGeometry& g, const Vec3& xi) {
  ContactForce out;
  const double fn = normal_force_magnitude(m, g.h);
  out.normal = fn * g.n;
  out.tangential = -m.kt * xi;
  return out;
}

// Keeps the spring in the current tangent plane with its length: xi <- |xi| P(xi)/|P(xi)|,
// P(xi) = xi - (xi.n) n.
inline Vec3 rotate_into_tangent_plane(const Vec3& xi, const Vec3& n) {
  const double len2 = norm2(xi);
  if (len2 == 0.0) return xi;
  const Vec3 p = xi - dot(xi, n) * n;
  const double p2 = norm2(p);
  if (p2 == 0.0) return Vec3{};
  return std::sqrt(len2 / p2) * p;
}

// Hookean normal force, tangential spring with history and Coulomb limit
// |k_t xi| <= mu_p (k_n delta - F_CL) (xi rescaled onto the limit when exceeded). Updates xi.
// F_CL = 0 is constant friction, |k_t xi| <= mu_p k_n delta. With the critical load model a
// contact whose spring force k_n delta is at most F_CL is frictionless and its spring erased, on
// every such step; above F_CL the limit grows from 0, so the force has no jump at the switch
// (LF-DEM's frictionlaw_criticalload, after Seto, Mari, Morris & Denn, PRL 111, 218301, 2013;
// docs/model.md, "Forces").
inline ContactForce contact_force(const ContactModel& m, const PairGeometry& g, const Vec3& du,
                                  double dt, Vec3& xi) {
  bool sliding = false, below_critical_load = false;
  const double fn = normal_force_magnitude(m, g.h);
  if (m.friction <= 0.0) {
    xi = Vec3{};
  } else if (fn <= m.critical_load) {
    xi = Vec3{};
    below_critical_load = true;
  } else {
    const Vec3 ut = du - dot(du, g.n) * g.n;
    xi = rotate_into_tangent_plane(xi, g.n) + dt * ut;
    const double ft_max = m.friction * (fn - m.critical_load);
    const double ft = m.kt * norm(xi);
    if (ft > ft_max) {
      xi *= ft_max / ft;
      sliding = true;
    }
  }
  ContactForce out = spring_forces(m, g, xi);
  out.sliding = sliding;
  out.below_critical_load = below_critical_load;
  return out;
}

}  // namespace densa::engine
