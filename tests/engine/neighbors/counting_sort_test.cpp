// engine/neighbors/counting_sort.hpp against a stable sort of the same entries, with 1, 2 and 3
// threads (the cell list and the pair list's incidence depend on its order: the run's bits do).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <random>
#include <vector>

#include "engine/neighbors/counting_sort.hpp"

namespace densa {
namespace {

struct Entry {
  std::uint32_t bucket, value;
};

// Items with one or two entries each, at random buckets (some left empty, some crowded).
std::vector<std::vector<Entry>> random_items(std::size_t items, std::size_t buckets,
                                             std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::uint32_t> bucket(0, static_cast<std::uint32_t>(buckets - 1));
  std::vector<std::vector<Entry>> out(items);
  std::uint32_t value = 0;
  for (auto& item : out) {
    const int entries = (rng() % 3 == 0) ? 1 : 2;
    for (int e = 0; e < entries; ++e) {
      // a few buckets take a third of the entries
      const std::uint32_t b = (rng() % 3 == 0) ? bucket(rng) % 7 : bucket(rng);
      item.push_back({b, value++});
    }
  }
  return out;
}

TEST(CountingSort, MatchesAStableSortWithOneTwoOrThreeThreads) {
  const int threads_before = omp_get_max_threads();
  std::vector<std::uint32_t> rows;  // kept across every sort below
  for (std::size_t items : {0u, 5u, 300u, 10007u}) {
    for (std::size_t buckets : {1u, 13u, 4096u}) {
      const auto input = random_items(items, buckets, 17 * items + buckets);
      std::vector<Entry> flat;
      for (const auto& item : input) flat.insert(flat.end(), item.begin(), item.end());
      std::vector<Entry> expect = flat;
      std::stable_sort(expect.begin(), expect.end(),
                       [](const Entry& a, const Entry& b) { return a.bucket < b.bucket; });
      for (int threads : {1, 2, 3}) {
        omp_set_num_threads(threads);
        std::vector<std::uint32_t> start, out;
        // The rows are the caller's and come dirty from the sorts before (other sizes, other
        // thread counts), as a rebuild's do.
        rows.resize(rows.size() + 7, 0xdeadbeefu);
        engine::counting_sort(
            items, buckets, flat.size(),
            [&](std::size_t k, auto&& sink) {
              for (const Entry& e : input[k]) sink(e.bucket, e.value);
            },
            start, out, rows);
        const auto what = testing::Message() << items << " items, " << buckets << " buckets, "
                                             << threads << " threads";
        ASSERT_EQ(start.size(), buckets + 1) << what;
        ASSERT_EQ(out.size(), flat.size()) << what;
        EXPECT_EQ(start.front(), 0u) << what;
        EXPECT_EQ(start.back(), flat.size()) << what;
        std::size_t k = 0;
        for (std::size_t b = 0; b < buckets; ++b) {
          ASSERT_LE(start[b], start[b + 1]) << what;
          for (std::uint32_t e = start[b]; e < start[b + 1]; ++e, ++k) {
            EXPECT_EQ(expect[k].bucket, b) << what;
            EXPECT_EQ(out[e], expect[k].value) << what << ", bucket " << b;
          }
        }
        EXPECT_EQ(k, flat.size()) << what;
      }
    }
  }
  omp_set_num_threads(threads_before);
}

}  // namespace
}  // namespace densa
