#include "engine/pair_ranges.hpp"

namespace densa::engine {

std::size_t PairRanges::range_of(std::size_t k) const {
  std::size_t r = k * ranges_ / npairs_;
  while (r + 1 < ranges_ && k >= end(r)) ++r;
  while (r > 0 && k < begin(r)) --r;
  return r;
}

void PairRanges::update(const PairList& pairs, std::size_t n_particles, std::size_t ranges) {
  if (ranges == 0) ranges = 1;
  if (pairs.revision() == revision_ && ranges == ranges_ && n_particles == n_ &&
      pairs.size() == npairs_)
    return;
  revision_ = pairs.revision();
  ranges_ = ranges;
  n_ = n_particles;
  npairs_ = pairs.size();
  cut_count_ = 0;
  if (ranges_ == 1) return;
  // Incidence entries are in increasing pair order: a particle's pairs span its first and last.
  const auto& start = pairs.incident_start();
  const auto& incident = pairs.incident();
  particle_cut_.assign(n_, 0);
  for (std::size_t i = 0; i < n_; ++i) {
    if (start[i] == start[i + 1]) continue;
    const std::size_t lo = incident[start[i]] >> 1, hi = incident[start[i + 1] - 1] >> 1;
    if (range_of(lo) != range_of(hi)) {
      particle_cut_[i] = 1;
      ++cut_count_;
    }
  }
  const auto& first = pairs.first();
  const auto& second = pairs.second();
  pair_cut_.resize(npairs_);
  for (std::size_t k = 0; k < npairs_; ++k)
    pair_cut_[k] = static_cast<std::uint8_t>((particle_cut_[first[k]] ? kFirstIsCut : 0) |
                                             (particle_cut_[second[k]] ? kSecondIsCut : 0));
}

}  // namespace densa::engine
