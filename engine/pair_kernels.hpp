// The pair physics as pure kernels over parameter structs (STYLE: LAMMPS granular sub-models,
// HOOMD evaluators). The loop over pairs lives once, in engine/force_compute.cpp.
//
// Geometry for a pair (SPEC §1 "Forces"): n = (r_i - r_j)/|r_i - r_j| points from j to i,
// h = |r_ij| - a_i - a_j, a' = min(a_i, a_j). The relative velocity of the surface points is
//   du = u_i - u_j - (l_i w_i + l_j w_j) x n,
// with lever arms l_i = a_i d/(a_i+a_j), l_j = a_j d/(a_i+a_j) (d = |r_ij|, l_i + l_j = d).
// At contact (d = a_i + a_j) these are the SPEC's arms a_i, a_j; for d != a_i + a_j they put
// both surface points at the same point of the centre line, which makes du exactly zero for a
// rigid rotation of the pair (objectivity) and makes the pair torques conserve angular momentum.
// Torques from a tangential force F_t acting on i: T_i = -l_i n x F_t, T_j = -l_j n x F_t.
#pragma once

#include <cmath>

#include "engine/vec3.hpp"

namespace densa::engine {

struct PairGeometry {
  Vec3 n;          // unit normal, from j to i
  double d = 0.0;  // centre distance
  double h = 0.0;  // surface gap (negative: overlap)
  double a_min = 0.0;
  double arm_i = 0.0, arm_j = 0.0;  // lever arms l_i, l_j
};

inline PairGeometry pair_geometry(const Vec3& r_ij, double ai, double aj) {
  PairGeometry g;
  g.d = norm(r_ij);
  g.n = (1.0 / g.d) * r_ij;
  g.h = g.d - ai - aj;
  g.a_min = ai < aj ? ai : aj;
  const double s = g.d / (ai + aj);
  g.arm_i = ai * s;
  g.arm_j = aj * s;
  return g;
}

// du = u_i - u_j - (l_i w_i + l_j w_j) x n   (du_lin = u_i - u_j, image velocity included).
inline Vec3 surface_velocity_difference(const PairGeometry& g, const Vec3& du_lin, const Vec3& wi,
                                        const Vec3& wj) {
  return du_lin - cross(g.arm_i * wi + g.arm_j * wj, g.n);
}

// ---- Lubrication (SPEC §1 item 2) ---------------------------------------------------------
struct LubricationModel {
  double viscosity = 0.1;
  double h_cut = 0.5;   // in units of a'
  double h_min = 1e-3;  // in units of a'
};

struct LubricationForce {
  Vec3 squeeze;  // on i
  Vec3 shear;    // on i (tangential: makes the torques)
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

// F_sq = -X_A (du.n) n, X_A = squeeze_pref / h;  F_sh = -Y_A (du - (du.n) n),
// Y_A = shear_pref ln(a'/h); h <- max(h, h_min a'); zero for h > h_cut a'.
inline bool lubrication_force(const LubricationModel& m, const PairGeometry& g, const Vec3& du,
                              double squeeze_pref, double shear_pref, LubricationForce& out) {
  if (g.h > m.h_cut * g.a_min) return false;
  const double h_floor = m.h_min * g.a_min;
  const double h = g.h > h_floor ? g.h : h_floor;
  const double un = dot(du, g.n);
  const Vec3 ut = du - un * g.n;
  const double xa = squeeze_pref / h;
  const double ya = shear_pref * std::log(g.a_min / h);
  out.squeeze = (-xa * un) * g.n;
  out.shear = -ya * ut;
  return true;
}

// ---- Contact (SPEC §1 item 3) -------------------------------------------------------------
struct ContactModel {
  double kn = 1e4;
  double kt = 1e4;
  double friction = 1.0;  // mu_p
};

struct ContactForce {
  Vec3 normal;      // k_n delta n, on i
  Vec3 tangential;  // -k_t xi, on i
  bool sliding = false;
};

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
// |k_t xi| <= mu_p k_n delta (xi rescaled onto the limit when exceeded). Updates xi.
inline ContactForce contact_force(const ContactModel& m, const PairGeometry& g, const Vec3& du,
                                  double dt, Vec3& xi) {
  ContactForce out;
  const double delta = -g.h;
  const double fn = m.kn * delta;
  out.normal = fn * g.n;
  if (m.friction <= 0.0) {
    xi = Vec3{};
    return out;
  }
  const Vec3 ut = du - dot(du, g.n) * g.n;
  xi = rotate_into_tangent_plane(xi, g.n) + dt * ut;
  const double ft_max = m.friction * fn;
  const double ft = m.kt * norm(xi);
  if (ft > ft_max) {
    xi *= ft_max / ft;
    out.sliding = true;
  }
  out.tangential = -m.kt * xi;
  return out;
}

}  // namespace densa::engine
