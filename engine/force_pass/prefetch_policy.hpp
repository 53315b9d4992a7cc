// What the force pass prefetches (engine/parallel/prefetch.hpp), chosen for each evaluation from
// the sizes unless run.prefetch sets it on or off: the pair loop's partners and the particle
// pass's own fields once the per-particle fields overflow L2; the pair records once they overflow
// 16 L2s (docs/performance.md, "Memory").
#pragma once

#include <cstddef>

#include "engine/parallel/prefetch.hpp"

namespace densa::engine {

class PrefetchPolicy {
 public:
  explicit PrefetchPolicy(PrefetchMode mode = PrefetchMode::automatic) : mode_(mode) {}
  PrefetchMode mode() const { return mode_; }
  void set_mode(PrefetchMode mode) { mode_ = mode; }

  // For an evaluation of `particles` particles and `pairs` pairs.
  void choose(std::size_t particles, std::size_t pairs);
  // What the last evaluation prefetched.
  bool partners() const { return partners_; }
  bool records() const { return records_; }

 private:
  PrefetchMode mode_;
  bool partners_ = false, records_ = false;
};

}  // namespace densa::engine
