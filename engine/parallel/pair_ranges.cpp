#include "engine/parallel/pair_ranges.hpp"

#include <algorithm>
#include <numeric>

#include "engine/parallel/huge_pages.hpp"

namespace densa::engine {

namespace {
// No range below this fraction of an equal share: a thread that was slow for a while still
// gets work, and comes back when it is fast again.
constexpr double kMinShareOfEqual = 0.25;
// Shares move only when the slowest range was more than this fraction above the mean.
constexpr double kTolerance = 0.03;
}  // namespace

std::size_t PairRanges::range_of(std::size_t k) const {
  // bounds_[r] <= k < bounds_[r + 1]
  return static_cast<std::size_t>(std::upper_bound(bounds_.begin(), bounds_.end(), k) -
                                  bounds_.begin()) -
         1;
}

void PairRanges::set_shares(std::vector<double> shares) {
  double sum = 0.0;
  for (double& s : shares) sum += s = std::max(s, 0.0);
  if (shares.empty() || !(sum > 0.0)) return;
  for (double& s : shares) s /= sum;
  share_ = std::move(shares);
  shares_changed_ = true;
}

void PairRanges::rebalance(const std::vector<double>& busy_seconds) {
  if (ranges_ < 2 || busy_seconds.size() != ranges_) return;
  const double mean =
      std::accumulate(busy_seconds.begin(), busy_seconds.end(), 0.0) / static_cast<double>(ranges_);
  const double slowest = *std::max_element(busy_seconds.begin(), busy_seconds.end());
  if (!(slowest > (1.0 + kTolerance) * mean)) return;
  std::vector<double> speed(ranges_);
  for (std::size_t r = 0; r < ranges_; ++r) {
    if (!(busy_seconds[r] > 0.0) || end(r) == begin(r)) return;
    speed[r] = static_cast<double>(end(r) - begin(r)) / busy_seconds[r];
  }
  const double total = std::accumulate(speed.begin(), speed.end(), 0.0);
  std::vector<double> next(ranges_);
  const double floor = kMinShareOfEqual / static_cast<double>(ranges_);
  for (std::size_t r = 0; r < ranges_; ++r)
    next[r] = std::max(floor, 0.5 * share_[r] + 0.5 * speed[r] / total);
  set_shares(std::move(next));
  ++rebalances_;
}

void PairRanges::update(const PairList& pairs, std::size_t n_particles, std::size_t ranges) {
  if (ranges == 0) ranges = 1;
  const bool same_list = pairs.revision() == revision_ && ranges == ranges_ && n_particles == n_ &&
                         pairs.size() == npairs_;
  if (same_list && !shares_changed_) return;
  // Only the shares moved: the cuts move with the bounds (move_cuts), no pass over the store.
  const bool cuts_move = same_list && ranges > 1;
  if (cuts_move) old_bounds_ = bounds_;
  if (share_.size() != ranges) {
    if (!share_.empty()) {
      if (earlier_share_.size() <= share_.size()) earlier_share_.resize(share_.size() + 1);
      earlier_share_[share_.size()] = share_;
    }
    if (ranges < earlier_share_.size() && earlier_share_[ranges].size() == ranges) {
      share_ = earlier_share_[ranges];
    } else {
      share_.assign(ranges, 1.0 / static_cast<double>(ranges));
    }
  }
  // Until the end, nothing says this split is current (an allocation that throws leaves it
  // to be recomputed at the next call).
  revision_ = ~std::uint64_t{0};
  ranges_ = ranges;
  n_ = n_particles;
  npairs_ = pairs.size();

  // Range bounds from the cumulative shares; particle bounds where the ranges' first listing
  // particles start (pairs are grouped by first in store order; clamped, for any list).
  const auto& first = pairs.first();
  bounds_.assign(ranges_ + 1, npairs_);
  particle_bounds_.assign(ranges_ + 1, n_);
  bounds_[0] = particle_bounds_[0] = 0;
  double cumulative = 0.0;
  for (std::size_t r = 1; r < ranges_; ++r) {
    cumulative += share_[r - 1];
    bounds_[r] = std::clamp(static_cast<std::size_t>(cumulative * static_cast<double>(npairs_)),
                            bounds_[r - 1], npairs_);
    const std::size_t p = bounds_[r] < npairs_ ? first[bounds_[r]] : n_;
    particle_bounds_[r] = std::clamp(p, particle_bounds_[r - 1], n_);
  }
  if (cuts_move) {
    move_cuts(pairs);
  } else if (ranges_ > 1) {
    find_cuts(pairs);
  } else {
    cut_list_.clear();
  }
  shares_changed_ = false;
  revision_ = pairs.revision();
}

void PairRanges::mark_if_cut(const PairList& pairs, std::size_t i, std::size_t finisher) {
  // Incidence entries are in increasing pair order: a particle's pairs span its first and last,
  // and those in its home range (the range of its first) come first. A cut particle's later
  // entries are its records: each flags its side of its pair.
  const std::uint32_t* start = pairs.incident_start().data();
  const std::uint32_t* incident = pairs.incident().data();
  if (start[i] == start[i + 1]) return;
  const std::size_t lo = incident[start[i]] >> 1, hi = incident[start[i + 1] - 1] >> 1;
  const std::size_t home = range_of(lo);
  if (home == range_of(hi)) return;
  std::uint32_t e = start[i];
  while ((incident[e] >> 1) < end(home)) ++e;
  record_from_[i] = e;
  // Records in ranges home + 1 .. range_of(hi): all in the finisher's own range, or not.
  const bool elsewhere = range_of(incident[e] >> 1) != finisher || range_of(hi) != finisher;
  particle_cut_[i] = static_cast<std::uint8_t>(kIsCut | (elsewhere ? kRecordsElsewhere : 0));
  for (; e < start[i + 1]; ++e)
    pair_cut_[incident[e] >> 1] |= (incident[e] & 1U) ? kSecondIsCut : kFirstIsCut;
  cut_list_.push_back(static_cast<std::uint32_t>(i));
}

void PairRanges::find_cuts(const PairList& pairs) {
  assign_on_huge_pages(particle_cut_, n_, {});
  assign_on_huge_pages(record_from_, n_, {});
  assign_on_huge_pages(pair_cut_, npairs_, {});
  cut_list_.clear();
  std::size_t finisher = 0;  // the range whose thread finishes particle i
  for (std::size_t i = 0; i < n_; ++i) {
    while (finisher + 1 < ranges_ && i >= particle_bounds_[finisher + 1]) ++finisher;
    mark_if_cut(pairs, i, finisher);
  }
}

void PairRanges::move_cuts(const PairList& pairs) {
  // A particle is cut when a bound b lies in (lo, hi], its pairs' span. One that the old bounds
  // did not cut but a new bound b' does had its lowest pair in [b, b') (b' above b) or its
  // highest in [b', b) (b' below): the old cut particles and the particles of the pairs between
  // an old bound and its new place are all that can be cut now. Their flags are cleared, then
  // each is looked at once (an old cut particle may be one of those pairs' too).
  const std::uint32_t* start = pairs.incident_start().data();
  const std::uint32_t* incident = pairs.incident().data();
  candidates_.swap(cut_list_);
  cut_list_.clear();
  for (const std::uint32_t i : candidates_) {
    particle_cut_[i] = 0;
    for (std::uint32_t e = record_from_[i]; e < start[i + 1]; ++e) pair_cut_[incident[e] >> 1] = 0;
  }
  const std::uint32_t* first = pairs.first().data();
  const std::uint32_t* second = pairs.second().data();
  for (std::size_t r = 1; r < ranges_; ++r)
    for (std::size_t k = std::min(old_bounds_[r], bounds_[r]),
                     k_end = std::max(old_bounds_[r], bounds_[r]);
         k < k_end; ++k) {
      candidates_.push_back(first[k]);
      candidates_.push_back(second[k]);
    }
  for (const std::uint32_t i : candidates_) {
    if (particle_cut_[i]) continue;  // already looked at, and cut
    const std::size_t finisher =
        static_cast<std::size_t>(
            std::upper_bound(particle_bounds_.begin() + 1,
                             particle_bounds_.begin() + static_cast<std::ptrdiff_t>(ranges_), i) -
            particle_bounds_.begin()) -
        1;
    mark_if_cut(pairs, i, finisher);
  }
  candidates_.clear();
}

}  // namespace densa::engine
