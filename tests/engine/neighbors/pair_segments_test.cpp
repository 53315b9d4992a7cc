// The pair list's near and far segments (engine/neighbors/pair_list.hpp): each block of listing
// particles gives its pairs in interaction range at the build first, then those in the skin; the
// pair pass batches the first and checks the distance of the second. Which segment a pair is in
// must not change any force: the same list as one near segment (what a checkpoint restores) gives
// the same bits, after the particles moved so that far pairs came into range and near ones left it.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>
#include <random>

#include "engine/force_pass/force_compute.hpp"
#include "engine/neighbors/pair_list.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Vec3;

std::vector<testing_support::Sphere> random_spheres(std::size_t n, double L, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, L), speed(-0.05, 0.05);
  std::vector<testing_support::Sphere> s(n);
  for (std::size_t k = 0; k < n; ++k) {
    s[k].position = {u(rng), u(rng), u(rng)};
    s[k].radius = (k % 2) ? 1.4 : 1.0;
    s[k].velocity = {speed(rng), speed(rng), speed(rng)};
    s[k].omega = {speed(rng), speed(rng), speed(rng)};
  }
  return s;
}

TEST(PairSegments, EachBlockListsItsPairsInRangeFirst) {
  const double L = 16.0;
  const auto store = testing_support::make_store(random_spheres(400, L, 5), 1.0);
  engine::LeesEdwardsBox box(L, 1e-3);
  box.set_strain(0.3);
  const engine::PairCutoff cutoff{0.5, 0.3};
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    engine::PairList list;
    list.build(store, box, cutoff, 1.4);
    const auto& seg = list.segment_start();
    const std::size_t blocks =
        (store.size() + engine::PairList::kBlockParticles - 1) / engine::PairList::kBlockParticles;
    ASSERT_EQ(seg.size(), 2 * blocks + 1);
    EXPECT_EQ(seg.front(), 0u);
    EXPECT_EQ(seg.back(), list.size());
    std::size_t near = 0, far = 0;
    for (std::size_t s = 0; s + 1 < seg.size(); ++s) {
      ASSERT_LE(seg[s], seg[s + 1]);
      const std::size_t block = s / 2;
      for (std::size_t k = seg[s]; k < seg[s + 1]; ++k) {
        const std::uint32_t i = list.first()[k], j = list.second()[k];
        EXPECT_EQ(i / engine::PairList::kBlockParticles, block) << "pair " << k;
        if (k > seg[s]) {
          EXPECT_LE(list.first()[k - 1], i) << "pair " << k;
        }
        const double reach = cutoff.list_distance(store.radius[i], store.radius[j]) - cutoff.skin;
        const double d = norm(box.minimum_image(store.position[i], store.position[j]).r);
        EXPECT_EQ(d < reach, s % 2 == 0) << "pair " << k << " at d = " << d;
        ++(s % 2 == 0 ? near : far);
      }
    }
    EXPECT_GT(near, 500u);
    EXPECT_GT(far, 100u);
  }
  // A list put in whole (a checkpoint's) is one near segment.
  engine::PairList list;
  list.build(store, box, cutoff, 1.4);
  engine::PairList copy;
  copy.assign(list.first(), list.second(), list.history(), store.size(), list.builds());
  EXPECT_EQ(copy.segment_start(), (std::vector<std::size_t>{0, list.size(), list.size()}));
}

bool bitwise_equal(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
}

TEST(PairSegments, FarPairsThatCameIntoRangeGetTheSameForcesAsInABatch) {
  const double L = 15.0;
  auto spheres = random_spheres(420, L, 9);
  const engine::PairCutoff cutoff{0.5, 0.4};
  engine::LeesEdwardsBox box(L, 0.02);
  engine::ParticleStore at_build = testing_support::make_store(spheres, 1.0);
  engine::PairList segmented;
  segmented.build(at_build, box, cutoff, 1.4);
  // Move every particle by up to a third of the skin, so that pairs cross the interaction range
  // both ways, and shear the box a little.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> step(-0.4 / 3.0 / std::sqrt(3.0),
                                              0.4 / 3.0 / std::sqrt(3.0));
  engine::ParticleStore moved = at_build;
  for (std::size_t k = 0; k < moved.size(); ++k) {
    moved.position[k] += Vec3{step(rng), step(rng), step(rng)};
    box.wrap(moved.position[k], moved.velocity[k]);
  }
  box.set_strain(0.01);
  // Some far pairs are in range now, and some near ones are not.
  std::size_t far_in = 0, near_out = 0;
  const auto& seg = segmented.segment_start();
  for (std::size_t s = 0; s + 1 < seg.size(); ++s)
    for (std::size_t k = seg[s]; k < seg[s + 1]; ++k) {
      const std::uint32_t i = segmented.first()[k], j = segmented.second()[k];
      const double reach = cutoff.list_distance(moved.radius[i], moved.radius[j]) - cutoff.skin;
      const bool in = norm(box.minimum_image(moved.position[i], moved.position[j]).r) < reach;
      far_in += (s % 2 == 1 && in) ? 1 : 0;
      near_out += (s % 2 == 0 && !in) ? 1 : 0;
    }
  ASSERT_GT(far_in, 10u);
  ASSERT_GT(near_out, 10u);

  for (bool lubrication : {true, false}) {
    engine::Parameters p;
    p.lubrication.enabled = lubrication;
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      for (bool detail : {false, true}) {
        engine::PairList whole;
        whole.assign(segmented.first(), segmented.second(), segmented.history(), moved.size(),
                     segmented.builds());
        engine::PairList lists[2] = {segmented, whole};
        engine::ParticleStore stores[2] = {moved, moved};
        for (int v = 0; v < 2; ++v) {
          engine::ForceCompute forces(p);
          forces.compute(stores[v], lists[v], box, engine::Activity{}, 0.0, 1e-4, 5e-5, detail);
        }
        const std::string what = "lubrication " + std::to_string(lubrication) + ", " +
                                 std::to_string(threads) + " threads, detail " +
                                 std::to_string(detail);
        EXPECT_TRUE(bitwise_equal(stores[0].force, stores[1].force)) << what;
        EXPECT_TRUE(bitwise_equal(stores[0].torque, stores[1].torque)) << what;
        EXPECT_TRUE(bitwise_equal(stores[0].velocity, stores[1].velocity)) << what;
        EXPECT_TRUE(bitwise_equal(stores[0].omega, stores[1].omega)) << what;
        EXPECT_TRUE(bitwise_equal(lists[0].history(), lists[1].history())) << what;
      }
    }
  }
}

}  // namespace
}  // namespace densa
