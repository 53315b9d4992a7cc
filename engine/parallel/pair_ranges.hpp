// How the pair pass splits the pair list between threads, and which particles that split cuts
// (docs/performance.md, "What makes it fast"). The pair list is cut into R contiguous ranges of
// pairs, range r for thread r. The pair pass adds each pair's force and torque straight into
// per-particle sums, in pair order, for every particle whose pairs all lie in one range: one
// thread adds to it, in the order of the list, so the sum is bitwise the one the incidence
// order gives. A particle whose pairs straddle two ranges ("cut") would be added to by two
// threads. Its pairs in its first range (its "home": its lowest pair indices, so the first
// terms of its sum) still go into its sum, by that range's thread; its pairs in later ranges
// write per-pair records, which it adds after the pass, in the same pair order. With one range
// no particle is cut.
//
// The ranges take shares of the list (equal at first); rebalance() moves them towards the
// threads' measured speeds. Every particle's sum is taken in pair order whatever the shares,
// so they change the timing, never the results.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/neighbors/pair_list.hpp"

namespace densa::engine {

enum PairCut : std::uint8_t {
  kFirstIsCut = 1,   // pair k is outside its first particle's home range: a record for it
  kSecondIsCut = 2,  // pair k is outside its second particle's home range: a record for it
};

enum ParticleCut : std::uint8_t {
  kIsCut = 1,             // the particle's pairs straddle ranges: it has records
  kRecordsElsewhere = 2,  // and some lie outside the range whose thread finishes it
};

class PairRanges {
 public:
  // Splits `pairs` into `ranges` ranges (at least 1) by the current shares and finds the cut
  // particles; a no-op when neither the list (its revision), the count nor the shares changed.
  // A count never used before starts from equal shares; one used before, from the shares it had
  // when the count last changed (a run that alternates thread counts, as `densa bench` does,
  // does not start over every time: at N = 10^6 an entry is shorter than the rebalancing).
  void update(const PairList& pairs, std::size_t n_particles, std::size_t ranges);

  // When the slowest range's `busy_seconds` (one per range) was more than 3 % above the mean,
  // moves each range's share halfway towards what its measured speed (pairs per second) would
  // balance. Takes effect at the next update().
  void rebalance(const std::vector<double>& busy_seconds);
  // Sets the shares outright (normalised; tests, benchmarks). Takes effect at the next update().
  void set_shares(std::vector<double> shares);
  const std::vector<double>& shares() const { return share_; }
  // How many times rebalance() moved the shares.
  std::int64_t rebalances() const { return rebalances_; }

  std::size_t ranges() const { return ranges_; }
  std::size_t begin(std::size_t r) const { return bounds_[r]; }
  std::size_t end(std::size_t r) const { return bounds_[r + 1]; }
  // The particles range r's thread finishes in the particle pass: those whose listed pairs
  // start in range r (every particle in exactly one range, in store order).
  std::size_t particle_begin(std::size_t r) const { return particle_bounds_[r]; }
  std::size_t particle_end(std::size_t r) const { return particle_bounds_[r + 1]; }
  // Per pair, kFirstIsCut | kSecondIsCut; nullptr when there is one range (nothing is cut).
  const std::uint8_t* pair_cuts() const { return ranges_ > 1 ? pair_cut_.data() : nullptr; }
  // Per particle, kIsCut when it is cut, with kRecordsElsewhere when some of its records are
  // another thread's (range's) pairs, which it then reads from that thread's cache; 0 when not
  // cut; nullptr when there is one range.
  const std::uint8_t* particle_cuts() const { return ranges_ > 1 ? particle_cut_.data() : nullptr; }
  std::size_t cut_particles() const { return cut_list_.size(); }
  // Per particle (valid for cut ones): its first incidence entry outside its home range, where
  // its records begin.
  const std::uint32_t* records_from() const { return record_from_.data(); }

 private:
  std::size_t range_of(std::size_t k) const;
  // Flags particle i (finished by range `finisher`) and its records when it is cut.
  void mark_if_cut(const PairList& pairs, std::size_t i, std::size_t finisher);
  // All cuts, from a pass over the store (a new list or range count).
  void find_cuts(const PairList& pairs);
  // The cuts after a move of the bounds alone (new shares): from the old cut particles and the
  // pairs between each old bound and its new place, not the whole store. At N = 10^6 a pass
  // over the store took about as long as the drift.
  void move_cuts(const PairList& pairs);

  std::size_t ranges_ = 0, npairs_ = 0, n_ = 0;
  std::uint64_t revision_ = ~std::uint64_t{0};
  bool shares_changed_ = false;
  std::int64_t rebalances_ = 0;
  std::vector<double> share_;
  std::vector<std::vector<double>> earlier_share_;  // [count]: the shares that count last had
  std::vector<std::size_t> bounds_{0, 0}, particle_bounds_{0, 0};
  std::vector<std::uint8_t> pair_cut_, particle_cut_;
  std::vector<std::uint32_t> record_from_;
  std::vector<std::uint32_t> cut_list_;    // the cut particles
  std::vector<std::uint32_t> candidates_;  // move_cuts' scratch, kept (no allocation per move)
  std::vector<std::size_t> old_bounds_;    // the bounds before a move
};

}  // namespace densa::engine
