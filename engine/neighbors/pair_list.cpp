#include "engine/neighbors/pair_list.hpp"
#include "engine/parallel/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <numeric>
#include <type_traits>

#include <omp.h>

#include "engine/neighbors/counting_sort.hpp"
#include "engine/parallel/huge_pages.hpp"

namespace densa::engine {

namespace {
// Revisions are unique across every list of the process, so that what is derived from one list
// (PairRanges) is never taken for another's.
std::uint64_t next_revision() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}

// How far j lies ahead of i in the store, cyclically: (j - i) mod n.
inline std::size_t cyclic_ahead(std::size_t i, std::size_t j, std::size_t n) {
  return j >= i ? j - i : j + n - i;
}

// Which of i and j lists the pair (each pair is listed once, in its owner's run): the one from
// which the other lies less than half the store ahead, cyclically. Pairs inside the store's
// index range go to the lower index; the pairs across the periodic boundary of the sort's
// slowest axis (first cells with last cells) go to the particle in the last cells. With the
// list cut into per-thread ranges, each cut then takes one boundary's pairs, not both (with
// both on the second thread, its particle pass takes 1.5-2 times the first's at N = 10^4-10^5:
// docs/performance.md, "The neighbour list").
// (Bitwise, not short-circuit: the search takes it without a branch.)
bool lists_pair(std::size_t i, std::size_t j, std::size_t n) {
  const std::size_t ahead = cyclic_ahead(i, j, n), behind = n - ahead;
  return (ahead != 0) & ((ahead < behind) | ((ahead == behind) & (i < j)));
}

// The pair {a, b} of store places, whichever comes first.
std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
}

// The pairs that particle i lists (lists_pair) within the list distance, found in the cells
// around it, for PairList::build's search. Each pair carries kNear when within interaction range
// now (the list distance without the skin). The candidates are tested without a branch:
// "listed" and "in range" are branches no predictor learns (docs/performance.md, "The neighbour
// list").
constexpr std::uint32_t kNear = 0x80000000u;

struct PartnerSearch {
  const ParticleStore& p;
  const LeesEdwardsBox& box;
  const PairCutoff& cutoff;
  const CellList& cells;
  std::size_t n;

  // i's partners appended to `out` in the order of the candidates (the 27 cells around i);
  // returns how many are near. `candidates` is scratch.
  std::uint32_t operator()(std::size_t i, std::vector<std::uint32_t>& candidates,
                           std::vector<std::uint32_t>& out) const {
    if (!cells.brute_force() && cells.all_in_box()) return in_runs(i, out);
    return by_minimum_image(i, candidates, out);
  }

 private:
  // A cell whose particles (indices lowest .. highest) all lie behind i, cyclically, holds no
  // pair that i lists (lists_pair): with the store in cell order, about half the 27 cells.
  // Skipping them leaves the list the same
  // (NeighborList.SkippingCellsBehindTheParticleLosesNoPairInACellSortedStore).
  auto may_list(std::size_t i) const {
    return [i, n = n](std::uint32_t lowest, std::uint32_t highest) {
      const std::size_t ahead = cyclic_ahead(i, lowest, n);
      return !(2 * ahead > n && ahead + (highest - lowest) <= n);
    };
  }

  // Candidate j of i (radius ai) at squared distance d2, listed by i if `by_index` (lists_pair)
  // and within the list distance; flagged near within the interaction range. Kept by advancing
  // the count.
  __attribute__((always_inline)) void take(std::uint32_t* kept, std::size_t& count,
                                           std::uint32_t& near, double ai, std::uint32_t j,
                                           double d2, bool by_index) const {
    const double rc = cutoff.list_distance(ai, p.radius[j]);
    const double reach = rc - cutoff.skin;
    const bool listed = by_index & (d2 < rc * rc), is_near = d2 < reach * reach;
    kept[count] = j | (static_cast<std::uint32_t>(is_near) << 31);
    count += static_cast<std::size_t>(listed);
    near += static_cast<std::uint32_t>(listed & is_near);
  }

  // The cells as runs of contiguous cells, each with its particles' image (CellList::
  // candidate_runs: the same images and bits as the minimum image, 9 runs instead of 27 cells,
  // 18 where z wraps); the runs wholly behind i skipped.
  std::uint32_t in_runs(std::size_t i, std::vector<std::uint32_t>& out) const {
    const Vec3 ri = p.position[i];
    const double ai = p.radius[i];
    const std::size_t at = out.size();
    std::size_t count = 0;
    std::uint32_t near = 0;
    CellList::CandidateRun runs[CellList::kMaxRuns];
    std::size_t bound = 0;
    const std::size_t nruns = cells.candidate_runs(ri, box, may_list(i), runs, bound);
    out.resize(at + bound);
    std::uint32_t* kept = out.data() + at;
    const std::uint32_t* sorted = cells.sorted().data();
    // A run wholly ahead of i, cyclically by less than half the store, is listed by i whole
    // (lists_pair): its candidates skip the test.
    auto wholly_listed = [&](std::uint32_t lowest, std::uint32_t highest) {
      const std::size_t ahead = cyclic_ahead(i, lowest, n);
      return ahead != 0 && 2 * (ahead + (highest - lowest)) < n;
    };
    auto scan_run = [&](const CellList::CandidateRun& run, auto whole) {
      for (std::uint32_t q = run.from; q < run.to; ++q) {
        const std::uint32_t j = sorted[q];
        Vec3 d = ri - p.position[j];
        d.y -= run.y_shift;
        d.x -= run.x_offset;
        d.x -= run.x_shift;
        d.z -= run.z_shift;
        take(kept, count, near, ai, j, norm2(d), decltype(whole)::value || lists_pair(i, j, n));
      }
    };
    for (std::size_t r = 0; r < nruns; ++r) {
      if (wholly_listed(runs[r].lowest, runs[r].highest)) {
        scan_run(runs[r], std::true_type{});
      } else {
        scan_run(runs[r], std::false_type{});
      }
    }
    out.resize(at + count);
    return near;
  }

  // A small box (brute force) or positions outside it: every candidate's minimum image, the
  // candidates gathered first.
  std::uint32_t by_minimum_image(std::size_t i, std::vector<std::uint32_t>& candidates,
                                 std::vector<std::uint32_t>& out) const {
    const Vec3 ri = p.position[i];
    const double ai = p.radius[i];
    const std::size_t at = out.size();
    std::size_t count = 0;
    std::uint32_t near = 0;
    candidates.clear();
    cells.for_each_candidate(ri, box, may_list(i),
                             [&](std::uint32_t j) { candidates.push_back(j); });
    const std::size_t m = candidates.size();
    out.resize(at + m);
    std::uint32_t* kept = out.data() + at;
    for (std::size_t q = 0; q < m; ++q) {
      const std::uint32_t j = candidates[q];
      take(kept, count, near, ai, j, norm2(box.minimum_image(ri, p.position[j]).r),
           lists_pair(i, j, n));
    }
    out.resize(at + count);
    return near;
  }
};
}  // namespace

// In four steps: the old list's springs, the search, the pairs put in place, their springs.
void PairList::build(const ParticleStore& p, const LeesEdwardsBox& box, const PairCutoff& cutoff,
                     double max_radius) {
  collect_springs();
  const std::size_t n = p.size();
  cells_.build(p.position, box, cutoff.list_distance(max_radius, max_radius));
  const std::size_t chunks = search(p, box, cutoff);
  place_pairs(n, chunks);
  carry_springs(n);
  build_incidence(n);
  if (scratch_.bytes() > kKeptScratchBytes) scratch_ = BuildScratch{};
  ++builds_;
}

void PairList::collect_springs() {
  // Carry the history of every pair with a nonzero spring, keyed by the two particles' places in
  // the store (remap() keeps the list in the store's current order, so the places of the old
  // pairs are the places the search finds). The new list asks for its keys block by block, in
  // particle order, so its lookups stay near each other in the sorted keys (keyed by ids they
  // were random). The spring belongs to (first, second): stored oriented by place order.
  // Each thread takes the springs of a share of the old pairs and sorts them; the sorted shares
  // are merged (the keys are unique: the same result for any number of threads).
  // The temporaries are the list's scratch_, emptied but kept from one build to the next.
  using Carried = BuildScratch::Carried;
  auto by_key = [](const Carried& a, const Carried& b) { return a.first < b.first; };
  const std::size_t old_pairs = i_.size();
  const auto max_threads = static_cast<std::size_t>(omp_get_max_threads());
  auto& carried_by = scratch_.carried_by;
  if (carried_by.size() < max_threads) carried_by.resize(max_threads);
  for (auto& share : carried_by) share.value.clear();
#pragma omp parallel if (opens_team(old_pairs))
  {
    const auto team = static_cast<std::size_t>(omp_get_num_threads());
    const auto me = static_cast<std::size_t>(omp_get_thread_num());
    std::vector<Carried>& mine = carried_by[me].value;
    for (std::size_t k = old_pairs * me / team; k < old_pairs * (me + 1) / team; ++k) {
      const Vec3& xi = history_[k];
      if (xi.x != 0.0 || xi.y != 0.0 || xi.z != 0.0)
        mine.emplace_back(pair_key(i_[k], j_[k]), i_[k] > j_[k] ? -xi : xi);
    }
    std::sort(mine.begin(), mine.end(), by_key);
  }
  std::vector<Carried>& carried = scratch_.carried;
  std::vector<Carried>& merged = scratch_.merged;
  // Thread 0's share, without a copy (emptied by the next build).
  carried.swap(carried_by[0].value);
  for (std::size_t t = 1; t < carried_by.size(); ++t) {
    const std::vector<Carried>& share = carried_by[t].value;
    if (share.empty()) continue;
    merged.resize(carried.size() + share.size());
    std::merge(carried.begin(), carried.end(), share.begin(), share.end(), merged.begin(), by_key);
    carried.swap(merged);
  }
}

std::size_t PairList::search(const ParticleStore& p, const LeesEdwardsBox& box,
                             const PairCutoff& cutoff) {
  // One search: each thread keeps the partners of a contiguous chunk of particles (the flag bit
  // marks the near ones) and counts them per particle; once the places are known (block by
  // block, the block's near pairs in particle order, then its far ones), the chunks are copied
  // there (place_pairs). The list is the same whatever the chunks. (Searching the cells twice,
  // once to count and once to fill, took 40-60 % longer.)
  // (every particle's counts are written by the search)
  const std::size_t n = p.size();
  const PartnerSearch visit{p, box, cutoff, cells_, n};
  const auto max_threads = static_cast<std::size_t>(omp_get_max_threads());
  resize_on_huge_pages(count_, n);
  resize_on_huge_pages(far_count_, n);
  auto& found = scratch_.found;
  auto& candidates_of = scratch_.candidates;
  if (found.size() < max_threads) found.resize(max_threads);
  if (candidates_of.size() < max_threads) candidates_of.resize(max_threads);
  for (auto& partners : found) partners.value.clear();
  std::size_t chunks = 1;
  std::exception_ptr failure;
#pragma omp parallel if (n >= kParallelThreshold)
  {
    const auto team = static_cast<std::size_t>(omp_get_num_threads());
    const auto me = static_cast<std::size_t>(omp_get_thread_num());
#pragma omp single
    chunks = team;
    try {
      std::vector<std::uint32_t>& candidates = candidates_of[me].value;
      std::vector<std::uint32_t>& out = found[me].value;
      for (std::size_t i = n * me / team; i < n * (me + 1) / team; ++i) {
        const std::size_t from = out.size();
        const std::uint32_t near = visit(i, candidates, out);
        count_[i] = near;
        far_count_[i] = static_cast<std::uint32_t>(out.size() - from) - near;
      }
    } catch (...) {
#pragma omp critical(densa_pair_list_failure)
      failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return chunks;
}

void PairList::place_pairs(std::size_t n, std::size_t chunks) {
  const auto& found = scratch_.found;
  const std::size_t blocks = (n + kBlockParticles - 1) / kBlockParticles;
  segment_start_.assign(2 * blocks + 1, 0);
  std::size_t at = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t lo = b * kBlockParticles, hi = std::min(n, lo + kBlockParticles);
    segment_start_[2 * b] = at;
    for (std::size_t i = lo; i < hi; ++i) at += count_[i];
    segment_start_[2 * b + 1] = at;
    for (std::size_t i = lo; i < hi; ++i) at += far_count_[i];
  }
  segment_start_[2 * blocks] = at;
  const std::size_t npairs = at;
  resize_on_huge_pages(i_, npairs);
  resize_on_huge_pages(j_, npairs);
#pragma omp parallel for schedule(static) if (n >= kParallelThreshold)
  for (std::size_t c = 0; c < chunks; ++c) {
    const std::uint32_t* next = found[c].value.data();
    const std::size_t lo = n * c / chunks, hi = n * (c + 1) / chunks;
    std::size_t near_at = 0, far_at = 0;
    for (std::size_t i = lo; i < hi; ++i) {
      if (i == lo || i % kBlockParticles == 0) {  // where i's block puts its pairs
        const std::size_t b = i / kBlockParticles;
        near_at = segment_start_[2 * b];
        far_at = segment_start_[2 * b + 1];
        for (std::size_t m = b * kBlockParticles; m < i; ++m) {
          near_at += count_[m];
          far_at += far_count_[m];
        }
      }
      for (const std::uint32_t* end = next + count_[i] + far_count_[i]; next != end; ++next) {
        const std::size_t k = (*next & kNear) ? near_at++ : far_at++;
        i_[k] = static_cast<std::uint32_t>(i);
        j_[k] = *next & ~kNear;
      }
    }
  }
}

void PairList::carry_springs(std::size_t n) {
  // Every new pair's spring: the carried one, or zero. The carried springs of the pairs whose
  // lower place is a are carried[carried_from[a] .. carried_from[a + 1]) (the keys are sorted,
  // lower place first): a pair looks through those few instead of searching them all (a binary
  // search per pair takes a tenth of a build: perf record of densa_microbench
  // --benchmark_filter=BM_PairListBuild).
  const std::vector<BuildScratch::Carried>& carried = scratch_.carried;
  std::vector<std::uint32_t>& carried_from = scratch_.carried_from;
  const std::size_t npairs = i_.size();
  if (!carried.empty()) {
    carried_from.resize(n + 1);
    const std::size_t nc = carried.size();
#pragma omp parallel for schedule(static) if (opens_team(nc))
    for (std::size_t e = 0; e <= nc; ++e) {
      // Entry e is the first of every lower place in (the previous entry's, its own].
      const std::size_t below = e == 0 ? 0 : (carried[e - 1].first >> 32) + 1;
      const std::size_t upto = e == nc ? n : std::min<std::size_t>(carried[e].first >> 32, n);
      for (std::size_t a = below; a <= upto; ++a) carried_from[a] = static_cast<std::uint32_t>(e);
    }
  }
  resize_on_huge_pages(history_, npairs);
#pragma omp parallel for schedule(static) if (opens_team(npairs))
  for (std::size_t k = 0; k < npairs; ++k) {
    Vec3 xi{};
    if (!carried.empty()) {
      const std::uint32_t a = i_[k], b = j_[k];
      const std::uint64_t key = pair_key(a, b);
      const std::size_t lower = std::min(a, b);
      for (std::uint32_t e = carried_from[lower]; e < carried_from[lower + 1]; ++e)
        if (carried[e].first == key) xi = a > b ? -carried[e].second : carried[e].second;
    }
    history_[k] = xi;
  }
}

std::size_t PairList::BuildScratch::bytes() const {
  auto of = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t total = of(carried) + of(merged) + of(carried_from) + of(sort_rows);
  for (const auto& share : carried_by) total += of(share.value);
  for (const auto& list : found) total += of(list.value);
  for (const auto& list : candidates) total += of(list.value);
  return total;
}

void PairList::remap(const std::vector<std::uint32_t>& order) {
  std::vector<std::uint32_t> new_index(order.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    new_index[order[k]] = static_cast<std::uint32_t>(k);
#pragma omp parallel for schedule(static) if (opens_team(i_.size()))
  for (std::size_t k = 0; k < i_.size(); ++k) {
    i_[k] = new_index[i_[k]];
    j_[k] = new_index[j_[k]];
  }
  build_incidence(order.size());
}

void PairList::build_incidence(std::size_t n) {
  revision_ = next_revision();
  const std::size_t npairs = i_.size();
  counting_sort(
      npairs, n, 2 * npairs,
      [&](std::size_t k, auto&& sink) {
        sink(i_[k], static_cast<std::uint32_t>(2 * k));
        sink(j_[k], static_cast<std::uint32_t>(2 * k + 1));
      },
      incident_start_, incident_, scratch_.sort_rows);
}

void PairList::assign(std::vector<std::uint32_t> i, std::vector<std::uint32_t> j,
                      std::vector<Vec3> xi, std::size_t n_particles, std::int64_t builds) {
  i_ = std::move(i);
  j_ = std::move(j);
  history_ = std::move(xi);
  builds_ = builds;
  segment_start_ = {0, i_.size(), i_.size()};
  build_incidence(n_particles);
}

}  // namespace densa::engine
