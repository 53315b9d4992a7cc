// PairRanges against a brute-force reading of the pair list: a particle is cut exactly when
// its pairs lie in more than one of the ranges; a pair's flag for a side is set when that side's
// particle is cut and the pair lies beyond its home range (the range of its lowest pair), and
// the particle's records begin at its first such entry.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "engine/neighbors/cell_list.hpp"
#include "engine/parallel/pair_ranges.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

engine::PairList random_list(std::size_t n, double L, unsigned seed, engine::ParticleStore& store) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, L);
  std::vector<testing_support::Sphere> s(n);
  for (std::size_t k = 0; k < n; ++k) {
    s[k].position = {u(rng), u(rng), u(rng)};
    s[k].radius = (k % 2) ? 1.4 : 1.0;
  }
  store = testing_support::make_store(s, 1.0);
  engine::PairList list;
  list.build(store, engine::LeesEdwardsBox(L, 0.0), engine::PairCutoff{0.5, 0.2}, 1.4);
  return list;
}

// 1500 spheres in a box of side 24, the store in cell order as the run keeps it
// (Simulation::spatial_sort), and their pair list.
engine::PairList sorted_list(engine::ParticleStore& store) {
  const double L = 24.0;
  random_list(1500, L, 5, store);
  const engine::LeesEdwardsBox box(L, 0.0);
  engine::CellList cells;
  cells.build(store.position, box, 3.7);
  store.permute(cells.sorted());
  engine::PairList list;
  list.build(store, box, engine::PairCutoff{0.5, 0.2}, 1.4);
  return list;
}

TEST(PairRanges, CutParticlesAreThoseWhosePairsLieInTwoRanges) {
  engine::ParticleStore store;
  const engine::PairList list = random_list(600, 18.0, 7, store);
  ASSERT_GT(list.size(), 1000u);
  std::size_t cut_kinds[2] = {0, 0};  // cut particles with all records at home, or elsewhere
  for (std::size_t ranges : {1u, 2u, 3u, 7u, 103u}) {
    engine::PairRanges pr;
    if (ranges == 3) pr.set_shares({0.7, 0.2, 0.1});  // uneven ranges too
    pr.update(list, store.size(), ranges);
    ASSERT_EQ(pr.ranges(), ranges);
    // The ranges tile the list, and their particles tile the store.
    EXPECT_EQ(pr.begin(0), 0u);
    EXPECT_EQ(pr.end(ranges - 1), list.size());
    EXPECT_EQ(pr.particle_begin(0), 0u);
    EXPECT_EQ(pr.particle_end(ranges - 1), store.size());
    for (std::size_t r = 1; r < ranges; ++r) {
      EXPECT_EQ(pr.begin(r), pr.end(r - 1));
      EXPECT_EQ(pr.particle_begin(r), pr.particle_end(r - 1));
      EXPECT_LE(pr.particle_begin(r - 1), pr.particle_begin(r));
    }
    if (ranges == 3) {
      EXPECT_NEAR(static_cast<double>(pr.end(0)), 0.7 * static_cast<double>(list.size()), 1.0);
      EXPECT_NEAR(static_cast<double>(pr.end(1)), 0.9 * static_cast<double>(list.size()), 1.0);
    }
    // Brute force: the set of ranges each particle's pairs fall in.
    std::vector<std::set<std::size_t>> in(store.size());
    std::vector<std::size_t> range_of(list.size());
    for (std::size_t k = 0; k < list.size(); ++k) {
      std::size_t r = 0;
      while (!(pr.begin(r) <= k && k < pr.end(r))) ++r;
      range_of[k] = r;
      in[list.first()[k]].insert(r);
      in[list.second()[k]].insert(r);
    }
    std::size_t cut = 0;
    for (std::size_t i = 0; i < store.size(); ++i) {
      const bool expect_cut = in[i].size() > 1;
      cut += expect_cut;
      if (ranges == 1) {
        EXPECT_EQ(pr.particle_cuts(), nullptr);
        continue;
      }
      // A cut particle's records are its pairs beyond its home range; "elsewhere" when one of
      // them lies outside the range whose thread finishes the particle.
      std::size_t finisher = 0;
      while (!(pr.particle_begin(finisher) <= i && i < pr.particle_end(finisher))) ++finisher;
      bool elsewhere = false;
      for (std::size_t r : in[i]) elsewhere = elsewhere || (r != *in[i].begin() && r != finisher);
      const std::uint8_t want =
          expect_cut ? static_cast<std::uint8_t>(engine::kIsCut |
                                                 (elsewhere ? engine::kRecordsElsewhere : 0))
                     : 0;
      EXPECT_EQ(pr.particle_cuts()[i], want) << "particle " << i;
      cut_kinds[want & engine::kRecordsElsewhere ? 1 : 0] += expect_cut;
    }
    EXPECT_EQ(pr.cut_particles(), cut);
    if (ranges == 1) {
      EXPECT_EQ(cut, 0u);
      EXPECT_EQ(pr.pair_cuts(), nullptr);
      continue;
    }
    EXPECT_GT(cut, 0u) << ranges;
    // The home range is the lowest range a particle's pairs lie in (std::set is ordered).
    auto beyond_home = [&](std::uint32_t i, std::size_t k) {
      return in[i].size() > 1 && range_of[k] != *in[i].begin();
    };
    std::size_t records = 0;
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::uint32_t i = list.first()[k], j = list.second()[k];
      const std::uint8_t want =
          static_cast<std::uint8_t>((beyond_home(i, k) ? engine::kFirstIsCut : 0) |
                                    (beyond_home(j, k) ? engine::kSecondIsCut : 0));
      EXPECT_EQ(pr.pair_cuts()[k], want) << "pair " << k;
      records += (want & engine::kFirstIsCut ? 1 : 0) + (want & engine::kSecondIsCut ? 1 : 0);
    }
    EXPECT_GT(records, 0u);
    // A cut particle's records begin at its first entry beyond its home range.
    for (std::size_t i = 0; i < store.size(); ++i) {
      if (in[i].size() < 2) continue;
      std::uint32_t e = list.incident_start()[i];
      while (range_of[list.incident()[e] >> 1] == *in[i].begin()) ++e;
      EXPECT_EQ(pr.records_from()[i], e) << "particle " << i;
    }
  }
  EXPECT_GT(cut_kinds[0], 0u);
  EXPECT_GT(cut_kinds[1], 0u);
}

// A range that took twice as long as the other gets a smaller share: halfway to the split that
// the measured speeds would balance (1/3 : 2/3 here), so 5/12 : 7/12.
TEST(PairRanges, RebalanceMovesTheSharesTowardsTheSpeeds) {
  engine::ParticleStore store;
  const engine::PairList list = random_list(600, 18.0, 7, store);
  engine::PairRanges pr;
  pr.update(list, store.size(), 2);
  const std::size_t half = pr.end(0);
  pr.rebalance({2.0, 1.0});
  EXPECT_EQ(pr.rebalances(), 1);
  ASSERT_EQ(pr.shares().size(), 2u);
  const double n0 = static_cast<double>(half), n1 = static_cast<double>(list.size() - half);
  const double expect0 = 0.5 * 0.5 + 0.5 * (n0 / 2.0) / (n0 / 2.0 + n1 / 1.0);
  EXPECT_NEAR(pr.shares()[0], expect0, 1e-12);
  EXPECT_NEAR(pr.shares()[0] + pr.shares()[1], 1.0, 1e-12);
  EXPECT_EQ(pr.end(0), half);  // until the next update
  pr.update(list, store.size(), 2);
  EXPECT_NEAR(static_cast<double>(pr.end(0)), expect0 * static_cast<double>(list.size()), 1.0);
  EXPECT_LT(pr.end(0), half);
  // A thread that stalled keeps a floor share, so that it comes back when it is fast again.
  for (int k = 0; k < 20; ++k) {
    pr.rebalance({1000.0, 1.0});
    pr.update(list, store.size(), 2);
  }
  EXPECT_GE(pr.shares()[0], 0.1);
  EXPECT_GT(pr.end(0), 0u);
}

// New shares move the cuts with the bounds (PairRanges::move_cuts, not a pass over the store):
// after every move, small or large, up or down, what a fresh split with the same shares finds.
TEST(PairRanges, CutsMovedWithTheBoundsAreThoseOfAFreshSplit) {
  engine::ParticleStore store;
  const engine::PairList list = sorted_list(store);
  const std::vector<std::vector<double>> moves[2] = {
      {{0.5, 0.5}, {0.48, 0.52}, {0.6, 0.4}, {0.1, 0.9}, {0.9, 0.1}, {0.5, 0.5}, {0.5001, 0.4999}},
      {{0.2, 0.3, 0.5}, {0.3, 0.3, 0.4}, {0.05, 0.9, 0.05}, {0.6, 0.1, 0.3}, {0.2, 0.3, 0.5}}};
  std::size_t compared = 0;
  for (const auto& sequence : moves) {
    const std::size_t ranges = sequence.front().size();
    engine::PairRanges moved;
    moved.set_shares(sequence.front());
    moved.update(list, store.size(), ranges);
    for (const auto& shares : sequence) {
      moved.set_shares(shares);
      moved.update(list, store.size(), ranges);
      engine::PairRanges fresh;
      fresh.set_shares(shares);
      fresh.update(list, store.size(), ranges);
      ASSERT_EQ(moved.cut_particles(), fresh.cut_particles());
      EXPECT_GT(fresh.cut_particles(), 0u);
      for (std::size_t r = 0; r < ranges; ++r) {
        ASSERT_EQ(moved.begin(r), fresh.begin(r));
        ASSERT_EQ(moved.particle_begin(r), fresh.particle_begin(r));
      }
      for (std::size_t i = 0; i < store.size(); ++i) {
        ASSERT_EQ(moved.particle_cuts()[i], fresh.particle_cuts()[i]) << "particle " << i;
        if (fresh.particle_cuts()[i]) {
          ASSERT_EQ(moved.records_from()[i], fresh.records_from()[i]) << "particle " << i;
        }
      }
      for (std::size_t k = 0; k < list.size(); ++k)
        ASSERT_EQ(moved.pair_cuts()[k], fresh.pair_cuts()[k]) << "pair " << k;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 12u);
}

// A thread count used before comes back with the shares it had (densa bench alternates 1 and 2
// threads on one run); a count never used starts from equal shares.
TEST(PairRanges, ACountUsedBeforeKeepsItsShares) {
  engine::ParticleStore store;
  const engine::PairList list = random_list(600, 18.0, 7, store);
  engine::PairRanges pr;
  pr.update(list, store.size(), 2);
  pr.set_shares({0.7, 0.3});
  pr.update(list, store.size(), 2);
  const std::size_t end0 = pr.end(0);
  EXPECT_NEAR(static_cast<double>(end0), 0.7 * static_cast<double>(list.size()), 1.0);
  pr.update(list, store.size(), 1);
  ASSERT_EQ(pr.shares().size(), 1u);
  EXPECT_EQ(pr.end(0), list.size());
  pr.update(list, store.size(), 3);
  ASSERT_EQ(pr.shares().size(), 3u);
  for (double s : pr.shares()) EXPECT_DOUBLE_EQ(s, 1.0 / 3.0);
  pr.update(list, store.size(), 2);
  ASSERT_EQ(pr.shares().size(), 2u);
  EXPECT_DOUBLE_EQ(pr.shares()[0], 0.7);
  EXPECT_EQ(pr.end(0), end0);
}

// What PairRanges derives is recomputed when the list changes, not only when its size does.
TEST(PairRanges, FollowsARebuiltList) {
  engine::ParticleStore store;
  engine::PairList list = random_list(400, 15.0, 11, store);
  engine::PairRanges pr;
  pr.update(list, store.size(), 2);
  const std::vector<std::uint8_t> before(pr.particle_cuts(), pr.particle_cuts() + store.size());
  // Reverse the store: the same pairs under other indices.
  std::vector<std::uint32_t> order(store.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    order[k] = static_cast<std::uint32_t>(order.size() - 1 - k);
  store.permute(order);
  list.remap(order);
  list.build(store, engine::LeesEdwardsBox(15.0, 0.0), engine::PairCutoff{0.5, 0.2}, 1.4);
  pr.update(list, store.size(), 2);
  std::vector<std::set<std::size_t>> in(store.size());
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::size_t r = k < pr.end(0) ? 0 : 1;
    in[list.first()[k]].insert(r);
    in[list.second()[k]].insert(r);
  }
  std::size_t differ = 0;
  for (std::size_t i = 0; i < store.size(); ++i) {
    EXPECT_EQ(pr.particle_cuts()[i] != 0, in[i].size() > 1) << i;
    differ += (pr.particle_cuts()[i] != 0) != (before[i] != 0);
  }
  EXPECT_GT(differ, 0u);
}

// On a spatially sorted store (as the run keeps it) two ranges have two seams: where the first
// range's cells meet the second's, and across the periodic boundary. The pair list gives each
// seam's pairs to a different range, so each thread sums the cut particles of one seam: both
// halves of the store hold cut particles, in like numbers.
TEST(PairRanges, EachHalfOfASortedStoreHoldsTheCutParticlesOfOneSeam) {
  engine::ParticleStore store;
  const engine::PairList list = sorted_list(store);
  engine::PairRanges pr;
  pr.update(list, store.size(), 2);
  std::size_t cut[2] = {0, 0};
  for (std::size_t i = 0; i < store.size(); ++i)
    if (pr.particle_cuts()[i]) ++cut[i < store.size() / 2 ? 0 : 1];
  EXPECT_GT(cut[0], 20u);
  EXPECT_GT(cut[1], 20u);
  EXPECT_LT(cut[0], 2 * cut[1]);
  EXPECT_LT(cut[1], 2 * cut[0]);
}

}  // namespace
}  // namespace densa
