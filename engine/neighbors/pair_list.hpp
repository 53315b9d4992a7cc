// The Verlet half list of interacting pairs with its per-pair contact history, and the
// incidence lists that let every particle sum its own pairs in a fixed order (no atomics,
// results independent of the thread count). Pairs are grouped by the particle that lists them
// (first), in store order, block by block (below); each pair is listed by the particle from which
// the other lies less than half the store ahead, cyclically (pair_list.cpp). History (the
// tangential spring xi) is carried from the old list to the new one by the pair's two places in
// the store; remap() keeps those current when the store is sorted, so a spring survives
// rebuilds, sorting and periodic wrapping.
//
// Within the grouping, the list is laid out in blocks of kBlockParticles listing particles: each
// block's pairs that were within interaction range at the build ("near": centre distance below
// a_i + a_j + h_cut a', the list distance without the skin) come first, in particle order, then
// its other pairs ("far": in the skin), likewise. The pair pass takes the near ones in batches
// and only checks the distance of the far ones, few of which come into range before the next
// rebuild (the branch on "in range" is then nearly always right: 1.03-1.09 times as fast at
// N = 10^4, docs/performance.md, "The neighbour list"). Which segment a pair is in changes the
// speed, never the result.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "engine/neighbors/cell_list.hpp"
#include "engine/parallel/cache_line.hpp"
#include "engine/state/lees_edwards_box.hpp"
#include "engine/state/particle_store.hpp"

namespace densa::engine {

struct PairCutoff {
  double lubrication_h_cut = 0.0;  // extra gap h_cut * a' (0 without lubrication)
  double skin = 0.0;
  double repulsion_gap = 0.0;  // extra gap h_R, absolute (0 without the repulsion)
  // Largest centre distance at which i and j can interact before the next rebuild:
  // a_i + a_j + max(h_cut a', h_R) + skin.
  double list_distance(double ai, double aj) const {
    const double a_min = ai < aj ? ai : aj;
    const double lub = lubrication_h_cut * a_min;
    return ai + aj + (repulsion_gap > lub ? repulsion_gap : lub) + skin;
  }
};

class PairList {
 public:
  static constexpr std::size_t kBlockParticles = 256;

  // Rebuilds the list for the current positions; history of surviving pairs is carried over.
  void build(const ParticleStore& p, const LeesEdwardsBox& box, const PairCutoff& cutoff,
             double max_radius);

  std::size_t size() const { return i_.size(); }
  const std::vector<std::uint32_t>& first() const { return i_; }
  const std::vector<std::uint32_t>& second() const { return j_; }
  std::vector<Vec3>& history() { return history_; }
  const std::vector<Vec3>& history() const { return history_; }

  // Pairs touching particle k: entries incident()[incident_start()[k] .. incident_start()[k+1]),
  // each entry = 2*pair + side (side 0: k is first, 1: k is second), in increasing pair order.
  const std::vector<std::uint32_t>& incident_start() const { return incident_start_; }
  const std::vector<std::uint32_t>& incident() const { return incident_; }

  // Segment s holds pairs segment_start()[s] .. segment_start()[s + 1]: even s near, odd s far
  // (an odd number of bounds; after assign(), one near segment holds the whole list).
  const std::vector<std::size_t>& segment_start() const { return segment_start_; }

  std::int64_t builds() const { return builds_; }
  // Changes whenever the pairs or their incidence change (build, remap, assign), and differs
  // from every other list's: what is derived from the list (PairRanges) is recomputed when it
  // differs.
  std::uint64_t revision() const { return revision_; }

  // Replace the whole list (checkpoint restore); rebuilds the incidence lists.
  void assign(std::vector<std::uint32_t> i, std::vector<std::uint32_t> j, std::vector<Vec3> xi,
              std::size_t n_particles, std::int64_t builds);
  // The store was permuted (new index k holds old particle order[k]): follow it, so that the
  // next build() still knows which particles each spring belongs to.
  void remap(const std::vector<std::uint32_t>& order);

 private:
  // build()'s steps: the old list's nonzero springs sorted by pair (scratch_.carried); each
  // particle's partners found in the cells, per thread (scratch_.found, count_, far_count_;
  // returns the number of chunks); the pairs put in place, block by block, near before far
  // (i_, j_, segment_start_); each new pair's carried spring or zero (history_).
  void collect_springs();
  std::size_t search(const ParticleStore& p, const LeesEdwardsBox& box, const PairCutoff& cutoff);
  void place_pairs(std::size_t n_particles, std::size_t chunks);
  void carry_springs(std::size_t n_particles);
  void build_incidence(std::size_t n_particles);

  CellList cells_;
  std::vector<std::uint32_t> i_, j_;
  std::vector<Vec3> history_;
  std::vector<std::uint32_t> incident_start_, incident_;
  std::vector<std::uint32_t> count_, far_count_;
  std::vector<std::size_t> segment_start_{0, 0, 0};
  // build()'s temporaries, emptied and refilled by every build but kept between builds, so that
  // a rebuild allocates nothing once the list has reached its size. (Every allocation of 128 KiB
  // or more is a mapping of its own, engine/parallel/huge_pages.hpp: a rebuild that allocated its
  // temporaries would map, fault in and unmap them, and the unmaps' TLB shootdowns interrupt the
  // other thread. At F_a = 10 with every sphere active, rebuilt every 30-40 steps, the rebuilds
  // take 19 % of the 2-thread time at N = 10^4 that way, and 10.5-10.7 % with the temporaries
  // kept: densa bench of a checkpoint of densa run bench/full_model.toml --set system.n=10000
  // --set active.fraction=1.0 --set active.force=10, --threads 2, the neigh% column.)
  // Kept up to kKeptScratchBytes only: at N = 10^6 they are some 60 MB, which the budget of 1 KiB
  // per particle cannot spare (peak RSS 974 against 944 MB), while their mapping costs a build
  // of that size little.
  static constexpr std::size_t kKeptScratchBytes = std::size_t{16} << 20;
  struct BuildScratch {
    using Carried = std::pair<std::uint64_t, Vec3>;  // pair_key, the spring
    // The per-thread vectors each on lines of their own (engine/parallel/cache_line.hpp).
    using PerThread = OnItsOwnLines<std::vector<std::uint32_t>>;
    std::vector<OnItsOwnLines<std::vector<Carried>>> carried_by;  // per thread, sorted
    std::vector<Carried> carried, merged;      // all carried springs, sorted by key
    std::vector<std::uint32_t> carried_from;   // per lower place, its first entry
    std::vector<PerThread> found, candidates;  // per thread
    std::vector<std::uint32_t> sort_rows;      // counting_sort's rows
    std::size_t bytes() const;                 // what the vectors hold (their capacities)
  };
  BuildScratch scratch_;
  std::int64_t builds_ = 0;
  std::uint64_t revision_ = 0;
};

}  // namespace densa::engine
