// Per-pair results of the last force evaluation, indexed like the pair list.
// - `state` is written at every evaluation.
// - `sum` is the pair's record, what the per-particle pass sums for a particle: the force on i
//   and the torque per unit radius, side by side in 48 bytes; zero for a pair that is apart. It
//   is written for every pair when the evaluation records the detail, and otherwise only for
//   the pairs of particles that two threads share (PairRanges): the others' pairs add straight
//   into per-particle sums (ForceCompute), which saves the records' memory traffic.
// - `hydro`, the lubrication part, is written only when the evaluation was asked to record
//   the detail (Simulation::set_pair_detail); `detail` says whether `sum` and `hydro` belong to
//   the last evaluation. The contact part is not stored: it follows from the positions and the
//   springs (ForceCompute::contact_forces), which is what keeps a 10^6-particle run under 1 KiB
//   per particle (docs/performance.md).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "engine/parallel/huge_pages.hpp"
#include "engine/vec3.hpp"

namespace densa::engine {

enum PairState : std::uint8_t {
  kPairApart = 0,               // beyond every cutoff
  kPairLubrication = 1,         // within the lubrication cutoff, not touching
  kPairContact = 2,             // touching (lubrication at h_min a' acts too, when enabled)
  kPairSliding = 4,             // flag on a contact at the Coulomb limit
  kPairRepulsion = 8,           // flag: within the repulsion's range h_R (docs/model.md, "Forces")
  kPairBelowCriticalLoad = 16,  // flag on a contact without friction: F_n <= F_CL
};

struct PairSum {
  Vec3 force;        // on i (contact + lubrication); -force on j
  Vec3 torque_unit;  // T_i = a_i * this, T_j = a_j * this (docs/model.md, "Forces")
};

struct PairForces {
  std::vector<PairSum> sum;
  std::vector<std::uint8_t> state;
  std::vector<Vec3> hydro;  // lubrication force on i (squeeze + shear, zero when apart);
                            // valid when `detail`, like `sum`
  bool detail = false;

  void resize(std::size_t n, bool with_detail) {
    resize_on_huge_pages(sum, n);
    resize_on_huge_pages(state, n);
    if (with_detail) resize_on_huge_pages(hydro, n);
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
