// Plain snapshots of the system handed to writers and the renderer (no engine types).
// Everything a .vtu particle, contact or box file holds; built by io/frame_builder.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace densa::io {

using Vec3d = std::array<double, 3>;

// The sheared periodic cell: [0,L)^3, the image above (y+L) displaced by +offset in x.
struct BoxFrame {
  double length = 0.0;
  double offset = 0.0;  // Lees–Edwards displacement in [0, L)
};

struct ParticleFrame {
  std::vector<Vec3d> position;
  std::vector<Vec3d> velocity;
  std::vector<Vec3d> nonaffine_velocity;      // u_i - gamma_dot y_i x
  std::vector<Vec3d> unwrapped;               // position in the unbounded sheared space
  std::vector<Vec3d> nonaffine_displacement;  // integral of (u_i - gamma_dot y_i x) dt from t = 0
  std::vector<Vec3d> omega;
  std::vector<Vec3d> force;             // total force at the last step
  std::vector<Vec3d> torque;            // total torque at the last step
  std::vector<Vec3d> active_direction;  // unit vector, zero for passive particles
  std::vector<double> radius;
  std::vector<std::int64_t> id;
  std::vector<std::int32_t> type;          // size class: 0 small, 1 large
  std::vector<std::int32_t> active;        // 1 if active
  std::vector<std::int32_t> coordination;  // number of contacts
  std::size_t size() const { return position.size(); }
};

// One entry per interacting pair (contacts, and optionally lubrication-only pairs).
// separation = minimum-image r_i - r_j (Lees–Edwards). The pair crosses a boundary when
// position_i - position_j differs from separation; writers then draw two half-segments:
// position_i -> position_i - separation/2 and position_j -> position_j + separation/2.
struct ContactFrame {
  std::vector<Vec3d> position_i;
  std::vector<Vec3d> position_j;
  std::vector<Vec3d> separation;
  std::vector<Vec3d> force;           // contact force on i (normal + tangential)
  std::vector<double> fn;             // |normal contact force|
  std::vector<double> ft;             // |tangential contact force|
  std::vector<double> overlap;        // delta = a_i + a_j - |r_ij| (negative for lubrication-only)
  std::vector<std::int32_t> sliding;  // 1 if at the Coulomb limit
  std::vector<std::int32_t> lubrication_only;  // 1 for a pair in lubrication range, not touching
  std::vector<std::int64_t> i;                 // particle ids
  std::vector<std::int64_t> j;
  std::size_t size() const { return position_i.size(); }
};

// One output instant.
struct Frame {
  double time = 0.0;
  double strain = 0.0;
  BoxFrame box;
  ParticleFrame particles;
  ContactFrame contacts;
};

}  // namespace densa::io
