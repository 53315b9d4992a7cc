// A stable counting sort of entries into buckets, on every thread of a team, with the same
// result for any number of threads: the cell list's particles by cell, the pair list's
// incidence (each pair's two entries by particle). Item k gives its entries, in order, through
// `entries(k, sink)`, which calls sink(bucket, value) for each; `entries_total` is the number of
// entries of all the items together. The result: bucket b holds
// out[start[b] .. start[b + 1]), its values in the order of their items, and of the entries of
// one item.
//
// Each thread takes a contiguous share of the items and counts its entries per bucket in a row
// of its own (threads x buckets); a scan over the buckets, each thread a share of
// them, gives every thread its places in each bucket, after those of the threads before it,
// which hold earlier items; the threads then write their entries there. (Serial, these passes
// and the neighbour build's other serial loops take about 30 % of a 2-thread rebuild at
// N = 10^5 while the other thread waits; run on every thread, they take a 2-thread rebuild to
// 0.90-0.94 of that time: densa_microbench --benchmark_filter=BM_NeighborRebuild;
// docs/performance.md, "The neighbour list".)
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "engine/parallel/huge_pages.hpp"
#include "engine/parallel/parallel.hpp"

namespace densa::engine {

// `rows` is the caller's, kept from one sort to the next (threads x buckets + threads values):
// a rebuild then allocates nothing once it has run at its size (a rebuild that allocates them
// maps, faults in and unmaps them, engine/parallel/huge_pages.hpp; PairList::BuildScratch).
template <class Entries>
void counting_sort(std::size_t items, std::size_t buckets, std::size_t entries_total,
                   Entries&& entries, std::vector<std::uint32_t>& start,
                   std::vector<std::uint32_t>& out, std::vector<std::uint32_t>& rows) {
  resize_on_huge_pages(start, buckets + 1);
  resize_on_huge_pages(out, entries_total);
  const bool team = opens_team(items);
  const std::size_t threads = team ? static_cast<std::size_t>(omp_get_max_threads()) : 1;
  resize_on_huge_pages(rows, threads * buckets + threads);
  std::uint32_t* const scratch = rows.data();
  std::uint32_t* const share_total = scratch + threads * buckets;
  auto body = [&](std::size_t me, std::size_t nt, auto&& barrier) {
    std::uint32_t* row = scratch + me * buckets;
    std::fill(row, row + buckets, 0u);
    const std::size_t item_from = items * me / nt, item_to = items * (me + 1) / nt;
    for (std::size_t k = item_from; k < item_to; ++k)
      entries(k, [&](std::size_t b, std::uint32_t) { ++row[b]; });
    barrier();
    // Each thread takes a share of the buckets: their total, then (after the totals of the
    // shares before it) each bucket's place, and each thread's place in it.
    const std::size_t b_from = buckets * me / nt, b_to = buckets * (me + 1) / nt;
    std::uint32_t sum = 0;
    for (std::size_t t = 0; t < nt; ++t)
      for (std::size_t b = b_from; b < b_to; ++b) sum += scratch[t * buckets + b];
    share_total[me] = sum;
    barrier();
    std::uint32_t at = 0;
    for (std::size_t t = 0; t < me; ++t) at += share_total[t];
    for (std::size_t b = b_from; b < b_to; ++b) {
      start[b] = at;
      for (std::size_t t = 0; t < nt; ++t) {  // the rows turn into each thread's next place in b
        const std::uint32_t count = scratch[t * buckets + b];
        scratch[t * buckets + b] = at;
        at += count;
      }
    }
    barrier();
    for (std::size_t k = item_from; k < item_to; ++k)
      entries(k, [&](std::size_t b, std::uint32_t value) { out[row[b]++] = value; });
  };
  if (team) {
#pragma omp parallel
    {
      const auto nt = static_cast<std::size_t>(omp_get_num_threads());
      body(static_cast<std::size_t>(omp_get_thread_num()), nt, [] {
#pragma omp barrier
      });
    }
  } else {
    body(0, 1, [] {});
  }
  start[buckets] = static_cast<std::uint32_t>(entries_total);
}

}  // namespace densa::engine
