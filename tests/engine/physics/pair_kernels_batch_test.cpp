// The batched lubrication resistances (engine/physics/pair_kernels_batch.hpp), two pairs at a time
// without a branch, against their one-pair twins (engine/physics/pair_kernels.hpp; docs/model.md,
// "Forces"): the same bits for every pair, whatever the batch length, the size classes and wherever
// the gaps lie.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "engine/physics/pair_kernels.hpp"
#include "engine/physics/pair_kernels_batch.hpp"

namespace densa {
namespace {

constexpr std::size_t kBatch = 16;

struct Batch {
  double d2[kBatch] = {}, d[kBatch] = {}, inv_d[kBatch] = {}, xa[kBatch] = {}, ya[kBatch] = {};
  double log_arg[kBatch + 1] = {};
  std::uint32_t log_of[kBatch + 1] = {};
  int cls[kBatch] = {};
  bool lub_on[kBatch] = {};
};

// Pair q of the batch against the one-pair geometry: out of reach, no lubrication and zero
// resistances (returns false); in reach, d and 1/d of the pair's own d² (returns true).
bool expect_reach_and_distance(const Batch& b, std::size_t q, double d2,
                               const engine::PairConstants& c) {
  if (!(d2 < c.reach2)) {
    EXPECT_FALSE(b.lub_on[q]);
    EXPECT_EQ(b.xa[q], 0.0);
    EXPECT_EQ(b.ya[q], 0.0);
    return false;
  }
  const double dist = std::sqrt(d2);
  EXPECT_EQ(b.d[q], dist);
  EXPECT_EQ(b.inv_d[q], 1.0 / dist);
  return true;
}

// The gap h / a' of a random pair of constants c: overlapping, at the floor, in the gap, at the
// cutoff, beyond it; -1 stands for "just inside the reach".
double random_gap(std::mt19937_64& rng, const engine::PairConstants& c) {
  std::uniform_int_distribution<int> pick_where(0, 6);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  switch (pick_where(rng)) {
    case 0:
      return -0.02 * unit(rng);
    case 1:
      return 1e-3 * unit(rng);
    case 2:
      return 1e-3 + 0.499 * unit(rng);
    case 3:
      return c.lub_gap_floor / c.a_min;
    case 4:
      return 0.5;
    case 5:
      return 0.5 + 0.5 * unit(rng);
    default:
      return -1.0;
  }
}

TEST(PairKernelsBatch, RegimesAreTheOnePairKernelsBitForBitForEveryBatchLength) {
  const engine::LubricationModel m{0.1, 0.5, 1e-3};
  engine::PairConstants table[4];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      table[2 * a + b] = engine::pair_constants(a ? 1.4 : 1.0, b ? 1.4 : 1.0, m);
  // The floor h_min a' moved to the bit of a gap sqrt(d2) - (a_i + a_j) that a distance gives
  // (d - (a_i + a_j) is a multiple of ulp(d), which 1e-3 a' is not), so that pairs can sit exactly
  // on the boundary between the floor and the gap.
  double d2_at_floor[4];
  for (int k = 0; k < 4; ++k) {
    engine::PairConstants& c = table[k];
    d2_at_floor[k] = (c.radius_sum + c.lub_gap_floor) * (c.radius_sum + c.lub_gap_floor);
    c.lub_gap_floor = std::sqrt(d2_at_floor[k]) - c.radius_sum;
  }
  std::mt19937_64 rng(41);
  std::uniform_int_distribution<int> pick_class(0, 3);
  int seen[4] = {0, 0, 0, 0},
      exactly_at_floor = 0;  // out of range, then by LubricationRegime: none, floor, gap
  for (std::size_t m_pairs = 0; m_pairs <= kBatch; ++m_pairs) {
    for (int round = 0; round < 300; ++round) {
      Batch b;
      for (std::size_t q = 0; q < m_pairs; ++q) {
        b.cls[q] = pick_class(rng);
        const engine::PairConstants& c = table[b.cls[q]];
        const double h = random_gap(rng, c);
        const double dist = c.radius_sum + h * c.a_min;
        b.d2[q] = h == -1.0 ? std::nextafter(c.reach2, 0.0) : dist * dist;
        if (h == c.lub_gap_floor / c.a_min) b.d2[q] = d2_at_floor[b.cls[q]];
      }
      const std::vector<double> d2_in(b.d2, b.d2 + kBatch);
      const std::size_t n_log = engine::batch_lubrication_regimes(
          table, b.d2, b.cls, m_pairs, b.d, b.inv_d, b.xa, b.ya, b.lub_on, b.log_arg, b.log_of);
      std::size_t expect_log = 0;
      for (std::size_t q = 0; q < m_pairs; ++q) {
        const engine::PairConstants& c = table[b.cls[q]];
        SCOPED_TRACE(::testing::Message()
                     << "pair " << q << " of " << m_pairs << ", d2 " << d2_in[q]);
        EXPECT_EQ(b.d2[q], d2_in[q]);
        if (!expect_reach_and_distance(b, q, d2_in[q], c)) {
          ++seen[0];
          continue;
        }
        const double dist = std::sqrt(d2_in[q]);
        double xa = 0.0, ya = 0.0, arg = 0.0;
        const engine::LubricationRegime regime =
            engine::lubrication_regime(c, dist - c.radius_sum, xa, ya, arg);
        ++seen[static_cast<int>(regime) + 1];
        exactly_at_floor += dist - c.radius_sum == c.lub_gap_floor ? 1 : 0;
        EXPECT_EQ(b.lub_on[q], regime != engine::LubricationRegime::none);
        EXPECT_EQ(b.xa[q], xa);
        EXPECT_EQ(b.ya[q], ya);
        if (regime == engine::LubricationRegime::gap) {
          ASSERT_LT(expect_log, n_log);
          EXPECT_EQ(b.log_of[expect_log], q);
          EXPECT_EQ(b.log_arg[expect_log], arg);
          ++expect_log;
        }
      }
      EXPECT_EQ(n_log, expect_log);
    }
  }
  // Out of range, at the floor and in the gap, many times each (none is a rounding edge case).
  for (int where : {0, 2, 3}) EXPECT_GT(seen[where], 100) << "where " << where;
  EXPECT_GT(exactly_at_floor, 100);
}

// The whole stage, logarithms included, against lubrication_resistances: X_A, Y_A and whether
// lubrication acts, to the bit, for gaps spread over the whole range (beyond the cutoff, the gap
// from h_min a' to h_cut a' on a logarithmic scale, below the floor, in an overlap) and for every
// pair of size classes, with the constants of a run (pair_constants, the floor where it falls).
TEST(PairKernelsBatch, ResistancesAreTheOnePairKernelsBitForBitOverEveryGap) {
  struct Setup {
    double a_small, a_large;
    engine::LubricationModel m;
  };
  for (const Setup& setup :
       {Setup{1.0, 1.4, {0.1, 0.5, 1e-3}}, Setup{1.0, 3.0, {2.5, 0.3, 1e-2}}}) {
    engine::PairConstants table[4];
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        table[2 * a + b] = engine::pair_constants(a ? setup.a_large : setup.a_small,
                                                  b ? setup.a_large : setup.a_small, setup.m);
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<int> pick_class(0, 3), pick_where(0, 5);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double h_min = setup.m.h_min, h_cut = setup.m.h_cut;
    int seen[4][3] = {};  // [class pair][LubricationRegime]
    int out_of_range = 0;
    for (std::size_t m_pairs = 0; m_pairs <= kBatch; ++m_pairs) {
      for (int round = 0; round < 400; ++round) {
        Batch b;
        for (std::size_t q = 0; q < m_pairs; ++q) {
          b.cls[q] = pick_class(rng);
          const engine::PairConstants& c = table[b.cls[q]];
          double h = 0.0;  // h / a'
          switch (pick_where(rng)) {
            case 0:  // in the gap, h_min a' to h_cut a' on a logarithmic scale
              h = h_min * std::pow(h_cut / h_min, unit(rng));
              break;
            case 1:  // below the floor
              h = h_min * unit(rng);
              break;
            case 2:  // an overlap, up to 0.2 a'
              h = -0.2 * unit(rng);
              break;
            case 3:  // beyond the cutoff, to 1.5 h_cut (out of range)
              h = h_cut * (1.0 + 0.5 * unit(rng));
              break;
            case 4:  // about the floor and the cutoff, a few ulp either way
              h = (unit(rng) < 0.5 ? h_min : h_cut) * (1.0 + 1e-15 * (unit(rng) - 0.5));
              break;
            default:  // the last squared distance in range
              h = -1.0;
              break;
          }
          const double dist = c.radius_sum + h * c.a_min;
          b.d2[q] = h == -1.0 ? std::nextafter(c.reach2, 0.0) : dist * dist;
        }
        const std::vector<double> d2_in(b.d2, b.d2 + kBatch);
        engine::batch_lubrication_resistances<kBatch>(table, b.d2, b.cls, m_pairs, b.d, b.inv_d,
                                                      b.xa, b.ya, b.lub_on);
        for (std::size_t q = 0; q < m_pairs; ++q) {
          const engine::PairConstants& c = table[b.cls[q]];
          SCOPED_TRACE(::testing::Message() << "pair " << q << " of " << m_pairs << ", class "
                                            << b.cls[q] << ", d2 " << d2_in[q]);
          if (!expect_reach_and_distance(b, q, d2_in[q], c)) {
            ++out_of_range;
            continue;
          }
          const double dist = std::sqrt(d2_in[q]);
          const double h = dist - c.radius_sum;
          double xa = 0.0, ya = 0.0, xa_r = 0.0, ya_r = 0.0, arg = 0.0;
          const bool on = engine::lubrication_resistances(c, h, xa, ya);
          ++seen[b.cls[q]][static_cast<int>(engine::lubrication_regime(c, h, xa_r, ya_r, arg))];
          ASSERT_EQ(b.lub_on[q], on);
          if (!on) continue;
          ASSERT_EQ(b.xa[q], xa) << "X_A at h = " << h;
          ASSERT_EQ(b.ya[q], ya) << "Y_A at h = " << h;
        }
      }
    }
    EXPECT_GT(out_of_range, 1000);
    for (int k = 0; k < 4; ++k) {
      EXPECT_GT(seen[k][static_cast<int>(engine::LubricationRegime::gap)], 1000) << "class " << k;
      EXPECT_GT(seen[k][static_cast<int>(engine::LubricationRegime::floor)], 1000) << "class " << k;
    }
  }
}

}  // namespace
}  // namespace densa
