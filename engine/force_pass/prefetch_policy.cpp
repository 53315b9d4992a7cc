#include "engine/force_pass/prefetch_policy.hpp"

#include <cstdint>

#include "engine/force_pass/pair_forces.hpp"
#include "engine/vec3.hpp"

namespace densa::engine {

void PrefetchPolicy::choose(std::size_t particles, std::size_t pairs) {
  // The gathered fields of a pair's partner: position, velocity, spin and type.
  const bool gathers_exceed_l2 =
      particles * (3 * sizeof(Vec3) + sizeof(std::int32_t)) > l2_cache_bytes();
  const bool records_exceed_caches = pairs * sizeof(PairSum) > 16 * l2_cache_bytes();
  partners_ = mode_ == PrefetchMode::on || (mode_ == PrefetchMode::automatic && gathers_exceed_l2);
  records_ =
      mode_ == PrefetchMode::on || (mode_ == PrefetchMode::automatic && records_exceed_caches);
}

}  // namespace densa::engine
