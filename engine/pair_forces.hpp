// Per-pair results of the last force evaluation, indexed like the pair list.
// - `sum` and `state` are written at every evaluation. `sum` holds what the per-particle pass
//   needs, side by side in one 48-byte record (one or two cache lines per pair at any N): the
//   force on i and the torque per unit radius; zero for a pair that is apart.
// - `hydro`, the lubrication part, is written only when the evaluation was asked to record
//   the detail (Simulation::set_pair_detail); `detail` says whether it belongs to the last
//   evaluation. The contact part is not stored: it follows from the positions and the springs
//   (ForceCompute::contact_forces), which is what keeps a 10^6-particle run under 1 KiB per
//   particle (docs/performance.md).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "engine/vec3.hpp"

namespace densa::engine {

enum PairState : std::uint8_t {
  kPairApart = 0,        // beyond every cutoff
  kPairLubrication = 1,  // within the lubrication cutoff, not touching
  kPairContact = 2,      // touching (lubrication at h_min a' acts too, when enabled)
  kPairSliding = 4,      // flag on a contact at the Coulomb limit
};

struct PairSum {
  Vec3 force;        // on i (contact + lubrication); -force on j
  Vec3 torque_unit;  // T_i = a_i * this, T_j = a_j * this (SPEC §1 torques)
};

struct PairForces {
  std::vector<PairSum> sum;
  std::vector<std::uint8_t> state;
  std::vector<Vec3> hydro;  // lubrication force on i (squeeze + shear, zero when apart);
                            // valid when `detail`
  bool detail = false;

  void resize(std::size_t n, bool with_detail) {
    sum.resize(n);
    state.resize(n);
    if (with_detail) hydro.resize(n);
    detail = with_detail;
  }
  // For the readers of the detail: a missing set_pair_detail(true) is a bug.
  void require_detail() const {
    if (!detail)
      throw std::logic_error(
          "pair force detail was not recorded at the last evaluation: call "
          "Simulation::set_pair_detail(true) before a step that is observed");
  }
};

}  // namespace densa::engine
