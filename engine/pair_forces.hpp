// Per-pair results of the last force evaluation (structure of arrays, indexed like the pair
// list). Only `state` is meaningful for a pair that is apart: the other arrays then hold stale
// values and every reader checks the state first. One place feeds the per-particle sums, the
// stress, the VTK contact network and the renderer.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/vec3.hpp"

namespace densa::engine {

enum PairState : std::uint8_t {
  kPairApart = 0,        // beyond every cutoff
  kPairLubrication = 1,  // within the lubrication cutoff, not touching
  kPairContact = 2,      // touching (lubrication at h_min a' acts too, when enabled)
  kPairSliding = 4,      // flag on a contact at the Coulomb limit
};

struct PairForces {
  std::vector<Vec3> contact;       // contact force on i (normal + tangential)
  std::vector<Vec3> hydro;         // lubrication force on i (squeeze + shear)
  std::vector<Vec3> torque_unit;   // T_i = a_i * this, T_j = a_j * this (SPEC §1 torques)
  std::vector<double> normal;      // k_n delta, 0 without contact
  std::vector<double> tangential;  // |F_t| of the contact
  std::vector<std::uint8_t> state;

  void resize(std::size_t n) {
    contact.resize(n);
    hydro.resize(n);
    torque_unit.resize(n);
    normal.resize(n);
    tangential.resize(n);
    state.resize(n);
  }
};

}  // namespace densa::engine
