// The Verlet pair list against a brute-force N^2 search, at several Lees–Edwards offsets and
// with 1 and 2 threads (every list type is checked against a brute-force reference).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include "engine/neighbors/cell_list.hpp"
#include "engine/neighbors/pair_list.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Vec3;

std::set<std::pair<std::int64_t, std::int64_t>> brute_force_pairs(const engine::ParticleStore& p,
                                                                  const engine::LeesEdwardsBox& box,
                                                                  const engine::PairCutoff& c) {
  std::set<std::pair<std::int64_t, std::int64_t>> s;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double rc = c.list_distance(p.radius[i], p.radius[j]);
      if (norm(box.minimum_image(p.position[i], p.position[j]).r) < rc)
        s.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    }
  return s;
}

// The list's pairs by the particles' ids, each pair once (a pair listed twice fails).
std::set<std::pair<std::int64_t, std::int64_t>> listed_pairs(const engine::PairList& list,
                                                             const engine::ParticleStore& store) {
  std::set<std::pair<std::int64_t, std::int64_t>> got;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const auto a = store.id[list.first()[k]], b = store.id[list.second()[k]];
    EXPECT_TRUE(got.insert({std::min(a, b), std::max(a, b)}).second) << "duplicate pair";
  }
  return got;
}

// n spheres at random in a box of side L, every second one large (a = 1.4, the others 1).
engine::ParticleStore random_bidisperse_store(std::size_t n, double L, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, L);
  std::vector<testing_support::Sphere> s(n);
  for (std::size_t k = 0; k < s.size(); ++k) {
    s[k].position = {u(rng), u(rng), u(rng)};
    s[k].radius = (k % 2) ? 1.4 : 1.0;
  }
  return testing_support::make_store(s, 1.0);
}

TEST(NeighborList, MatchesBruteForceAtAnyOffsetWithOneAndTwoThreads) {
  const double L = 16.0;
  const auto store = random_bidisperse_store(400, L, 42);
  const engine::PairCutoff cutoff{0.5, 0.2};
  for (double strain : {0.0, 0.13, 0.5, 0.77}) {
    engine::LeesEdwardsBox box(L, 1e-3);
    box.set_strain(strain);
    const auto expect = brute_force_pairs(store, box, cutoff);
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      engine::PairList list;
      list.build(store, box, cutoff, 1.4);
      const auto got = listed_pairs(list, store);
      EXPECT_EQ(got, expect) << "strain " << strain << " threads " << threads;
      EXPECT_GT(got.size(), 100u);
    }
  }
}

// The store in cell order, as the step loop keeps it (Simulation::spatial_sort): then about
// half the 27 cells around a particle hold only particles behind it, which the search skips
// (the visit_run of CellList::candidate_runs). No pair may be lost with them, at any offset,
// in a box of 7 cells per side, nor with the store's order partly worn (a few particles moved).
TEST(NeighborList, SkippingCellsBehindTheParticleLosesNoPairInACellSortedStore) {
  const double L = 26.0;
  auto store = random_bidisperse_store(1500, L, 7);
  const engine::PairCutoff cutoff{0.5, 0.2};
  engine::CellList cells;
  cells.build(store.position, engine::LeesEdwardsBox(L, 0.0), cutoff.list_distance(1.4, 1.4));
  ASSERT_EQ(cells.cells_per_side(), 7);
  store.permute(cells.sorted());
  for (int worn : {0, 1}) {
    if (worn) {  // the store's order wears out under shear: some particles leave their cells
      std::mt19937_64 rng(3);
      std::uniform_real_distribution<double> u(0, L);
      for (std::size_t k = 0; k < store.size(); k += 17)
        store.position[k] = {u(rng), u(rng), u(rng)};
    }
    for (double strain : {0.0, 0.21, 0.5}) {
      engine::LeesEdwardsBox box(L, 1e-3);
      box.set_strain(strain);
      const auto expect = brute_force_pairs(store, box, cutoff);
      engine::PairList list;
      list.build(store, box, cutoff, 1.4);
      const auto got = listed_pairs(list, store);
      EXPECT_EQ(got, expect) << "strain " << strain << " worn " << worn;
      EXPECT_GT(got.size(), 1000u);
    }
  }
}

// Spheres on the box's faces, edges and corners: coordinates 0 and the largest double below L
// (whose cell coordinate x / cell side may round up to the number of cells), beside spheres
// just inside, at several offsets. The search takes each neighbour cell's image from how far its
// raw coordinate lies outside the box (CellList::candidate_runs); the list must still be the
// brute force's, and each listed pair's near flag that of the minimum image.
TEST(NeighborList, SpheresOnTheBoxFacesFindTheirImagesAtAnyOffset) {
  // 5 cells per side, whose side makes (the largest double below L) / side round up to 5.
  const double L = 20.02;
  const double top = std::nextafter(L, 0.0);
  std::vector<testing_support::Sphere> s;
  const double at[] = {0.0, 0.7, L / 2, L - 1.3, top};
  for (double x : at)
    for (double y : at)
      for (double z : at) {
        testing_support::Sphere sp;
        sp.position = {x, y, z};
        sp.radius = s.size() % 2 ? 1.4 : 1.0;
        s.push_back(sp);
      }
  const auto store = testing_support::make_store(s, 1.0);
  const engine::PairCutoff cutoff{0.5, 0.2};
  engine::CellList cells;
  cells.build(store.position, engine::LeesEdwardsBox(L, 0.0), cutoff.list_distance(1.4, 1.4));
  ASSERT_EQ(cells.cells_per_side(), 5);
  ASSERT_EQ(std::floor(top / (L / 5)), 5.0);  // the edge the test is about
  for (double strain : {0.0, 0.1, 0.5, 0.9999}) {
    engine::LeesEdwardsBox box(L, 1e-3);
    box.set_strain(strain);
    const auto expect = brute_force_pairs(store, box, cutoff);
    engine::PairList list;
    list.build(store, box, cutoff, 1.4);
    EXPECT_EQ(listed_pairs(list, store), expect) << "strain " << strain;
    EXPECT_GT(expect.size(), 200u);
    // Near pairs (within the interaction range, the list distance less the skin) come first in
    // their block (PairList::segment_start): each pair's segment says whether it is near.
    const auto& seg = list.segment_start();
    for (std::size_t b = 0; b + 1 < seg.size(); ++b)
      for (std::size_t k = seg[b]; k < seg[b + 1]; ++k) {
        const auto i = list.first()[k], j = list.second()[k];
        const double reach = cutoff.list_distance(store.radius[i], store.radius[j]) - cutoff.skin;
        const double d2 = norm2(box.minimum_image(store.position[i], store.position[j]).r);
        EXPECT_EQ(d2 < reach * reach, b % 2 == 0) << "pair " << k << " strain " << strain;
      }
  }
}

// Positions outside the box (a store filled by hand; the engine wraps its own): the search
// falls back to the minimum image of every candidate, and the list is still the brute force's.
TEST(NeighborList, PositionsOutsideTheBoxStillFindEveryPair) {
  const double L = 16.0;
  auto store = random_bidisperse_store(400, L, 42);
  for (std::size_t k = 0; k < store.size(); k += 3) store.position[k].x += L;
  for (std::size_t k = 1; k < store.size(); k += 5) store.position[k].z -= L;
  const engine::PairCutoff cutoff{0.5, 0.2};
  for (double strain : {0.0, 0.3}) {
    engine::LeesEdwardsBox box(L, 1e-3);
    box.set_strain(strain);
    engine::PairList list;
    list.build(store, box, cutoff, 1.4);
    const auto expect = brute_force_pairs(store, box, cutoff);
    EXPECT_EQ(listed_pairs(list, store), expect) << "strain " << strain;
    EXPECT_GT(expect.size(), 100u);
  }
}

// The runs of cells list the pairs in the order the cells gave them (the run's bits depend on
// it): a store in the box (runs) against the same spheres with one moved by a box length (the
// fallback, every candidate's minimum image over the 27 cells), pair for pair, in boxes of 3 and
// 6 cells per side, sheared.
TEST(NeighborList, RunsOfCellsListThePairsInTheOrderOfTheCells) {
  for (const double L : {11.5, 23.0}) {
    const auto in_box = random_bidisperse_store(L < 20 ? 60 : 480, L, 11);
    auto moved = in_box;
    moved.position[5].x += L;
    const engine::PairCutoff cutoff{0.5, 0.2};
    engine::CellList cells;
    cells.build(in_box.position, engine::LeesEdwardsBox(L, 0.0), cutoff.list_distance(1.4, 1.4));
    ASSERT_EQ(cells.cells_per_side(), L < 20 ? 3 : 6);
    for (double strain : {0.0, 0.37}) {
      engine::LeesEdwardsBox box(L, 1e-3);
      box.set_strain(strain);
      engine::PairList runs, fallback;
      runs.build(in_box, box, cutoff, 1.4);
      fallback.build(moved, box, cutoff, 1.4);
      ASSERT_GT(runs.size(), 20u);
      EXPECT_EQ(runs.first(), fallback.first()) << "L " << L << " strain " << strain;
      EXPECT_EQ(runs.second(), fallback.second()) << "L " << L << " strain " << strain;
      EXPECT_EQ(runs.segment_start(), fallback.segment_start());
      EXPECT_EQ(listed_pairs(runs, in_box), brute_force_pairs(in_box, box, cutoff));
    }
  }
}

// The build searches in one chunk of particles per thread and copies the chunks into the block
// layout; 3 threads cut 1000 particles inside blocks of 256. The list must be the same, pair for
// pair, whatever the chunks: the run's bits depend on its order.
TEST(NeighborList, SameListInTheSameOrderWithOneTwoOrThreeThreads) {
  const double L = 19.0;
  const auto store = random_bidisperse_store(1000, L, 11);
  engine::LeesEdwardsBox box(L, 1e-3);
  box.set_strain(0.3);
  const engine::PairCutoff cutoff{0.5, 0.2};
  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(1);
  engine::PairList one;
  one.build(store, box, cutoff, 1.4);
  ASSERT_GT(one.size(), 2000u);
  ASSERT_GT(one.segment_start().size(), 7u);  // 4 blocks: 9 bounds
  for (int threads : {2, 3}) {
    omp_set_num_threads(threads);
    engine::PairList list;
    list.build(store, box, cutoff, 1.4);
    EXPECT_EQ(list.first(), one.first()) << threads << " threads";
    EXPECT_EQ(list.second(), one.second()) << threads << " threads";
    EXPECT_EQ(list.segment_start(), one.segment_start()) << threads << " threads";
    EXPECT_EQ(list.incident(), one.incident()) << threads << " threads";
  }
  omp_set_num_threads(threads_before);
}

TEST(NeighborList, IncidenceListsEveryPairOfEveryParticleInPairOrder) {
  const double L = 12.0;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, L);
  std::vector<testing_support::Sphere> s(150);
  for (auto& sp : s) sp.position = {u(rng), u(rng), u(rng)};
  const auto store = testing_support::make_store(s, 1.0);
  engine::LeesEdwardsBox box(L, 0.0);
  engine::PairList list;
  list.build(store, box, engine::PairCutoff{0.5, 0.3}, 1.0);
  std::size_t entries = 0;
  for (std::size_t i = 0; i < store.size(); ++i) {
    std::uint32_t last = 0;
    for (auto e = list.incident_start()[i]; e < list.incident_start()[i + 1]; ++e) {
      const auto entry = list.incident()[e];
      const auto k = entry >> 1;
      EXPECT_EQ((entry & 1U) ? list.second()[k] : list.first()[k], i);
      EXPECT_GE(entry, last);
      last = entry;
      ++entries;
    }
  }
  EXPECT_EQ(entries, 2 * list.size());
}

TEST(NeighborList, ContactHistorySurvivesRebuildsAndReordering) {
  const double L = 12.0;
  std::vector<testing_support::Sphere> s(3);
  s[0].position = {1, 1, 1};
  s[1].position = {2.99, 1, 1};  // touching 0
  s[2].position = {8, 8, 8};
  auto store = testing_support::make_store(s, 1.0);
  engine::LeesEdwardsBox box(L, 0.0);
  engine::PairList list;
  const engine::PairCutoff c{0.5, 0.2};
  list.build(store, box, c, 1.0);
  ASSERT_EQ(list.size(), 1u);
  list.history()[0] = Vec3{0, 1e-3, 0};  // spring of (first, second)
  const bool first_is_zero = store.id[list.first()[0]] == 0;
  // Reverse the particle order: the pair is found as (1, 0) now; the spring flips sign with it.
  store.permute({2, 1, 0});
  list.remap({2, 1, 0});
  list.build(store, box, c, 1.0);
  ASSERT_EQ(list.size(), 1u);
  const bool now_first_is_zero = store.id[list.first()[0]] == 0;
  const double sign = first_is_zero == now_first_is_zero ? 1.0 : -1.0;
  EXPECT_NEAR(list.history()[0].y, sign * 1e-3, 1e-18);
}

// A list keeps its build's temporaries from one build to the next (PairList::BuildScratch): a
// rebuild from them, left over from other stores, sizes, springs and thread counts, gives the
// list, order and springs that a list built once from the same old pairs gives.
TEST(NeighborList, ARebuildFromKeptTemporariesEqualsAFreshBuild) {
  const double L = 19.0;
  const engine::PairCutoff cutoff{0.5, 0.2};
  const int threads_before = omp_get_max_threads();
  engine::PairList kept;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> spring(-1e-3, 1e-3);
  std::size_t compared = 0;
  for (const auto& [n, seed, threads] : {std::tuple{1000u, 11u, 2}, std::tuple{600u, 12u, 1},
                                         std::tuple{1200u, 13u, 3}, std::tuple{1000u, 14u, 2}}) {
    const auto store = random_bidisperse_store(n, L, seed);
    engine::LeesEdwardsBox box(L, 1e-3);
    box.set_strain(0.1 * seed);
    omp_set_num_threads(threads);
    // The old list of this store, with springs on a third of its pairs, for both to carry.
    engine::PairList old;
    old.build(store, box, cutoff, 1.4);
    for (std::size_t k = 0; k < old.size(); k += 3)
      old.history()[k] = Vec3{spring(rng), spring(rng), spring(rng)};
    // Both take the old pairs and springs through assign, then build: the fresh list with no
    // temporaries yet, the kept one with those of the builds before (other stores).
    engine::PairList fresh;
    fresh.assign(old.first(), old.second(), old.history(), store.size(), old.builds());
    fresh.build(store, box, cutoff, 1.4);
    kept.assign(old.first(), old.second(), old.history(), store.size(), old.builds());
    kept.build(store, box, cutoff, 1.4);
    ASSERT_GT(kept.size(), 1000u);
    EXPECT_EQ(kept.first(), fresh.first()) << n;
    EXPECT_EQ(kept.second(), fresh.second()) << n;
    EXPECT_EQ(kept.segment_start(), fresh.segment_start()) << n;
    EXPECT_EQ(kept.incident(), fresh.incident()) << n;
    EXPECT_EQ(kept.incident_start(), fresh.incident_start()) << n;
    std::size_t springs = 0;
    for (std::size_t k = 0; k < kept.size(); ++k) {
      const Vec3 a = kept.history()[k], b = fresh.history()[k];
      ASSERT_TRUE(a.x == b.x && a.y == b.y && a.z == b.z) << n << " pair " << k;
      springs += a.x != 0.0;
    }
    EXPECT_GT(springs, kept.size() / 4) << n;
    ++compared;
  }
  EXPECT_EQ(compared, 4u);
  omp_set_num_threads(threads_before);
}

}  // namespace
}  // namespace densa
