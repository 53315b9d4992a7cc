// One active particle's run-and-tumble clock, kept beside the particle in the store (it moves
// with it when the store is sorted): its phase p_i and its last tumble index k_i with the
// direction e_i of that run (SPEC §1 item 4). It is a cache of what the seed and the id fix: a
// default clock is filled on first use, so it is not saved in checkpoints.
#pragma once

#include <cstdint>
#include <limits>

#include "engine/vec3.hpp"

namespace densa::engine {

struct TumbleClock {
  double phase = -1.0;  // < 0: not known yet
  std::int64_t index = std::numeric_limits<std::int64_t>::min();
  Vec3 direction{};
};

}  // namespace densa::engine
