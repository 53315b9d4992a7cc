// One active particle's run-and-tumble clock, kept beside the particle in the store (it moves
// with it when the store is sorted): its run (tumble index k_i) with that run's direction e_i,
// and what finds the next tumble (docs/model.md, "Activity"): the fixed clock's phase p_i, a
// cache of what the seed and the id fix, or the Poisson clock's end of the run. A default clock
// is filled on first use; checkpoints save the index and the end of the run.
#pragma once

#include <cstdint>
#include <limits>

#include "engine/vec3.hpp"

namespace densa::engine {

struct TumbleClock {
  static constexpr std::int64_t kNoRun = std::numeric_limits<std::int64_t>::min();
  double phase = -1.0;   // fixed clock: p_i; < 0: not known yet
  double run_end = 0.0;  // Poisson clock: where run `index` ends, in persistence times since t_on
  std::int64_t index = kNoRun;  // the run whose direction is held; kNoRun: none yet
  Vec3 direction{};
};

}  // namespace densa::engine
