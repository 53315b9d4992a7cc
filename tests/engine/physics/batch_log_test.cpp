// The batch logarithm of the pair loop (engine/physics/batch_log.hpp) against std::log, and the
// lubrication the pair loop applies, with its logarithms taken in batches, against the
// one-pair kernel (docs/model.md, "Forces").
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "engine/force_pass/force_compute.hpp"
#include "engine/neighbors/pair_list.hpp"
#include "engine/physics/activity.hpp"
#include "engine/physics/batch_log.hpp"
#include "engine/physics/pair_kernels.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Vec3;

// Units in the last place of y between y and its neighbour towards zero.
double ulps_apart(double value, double reference) {
  const double ulp = std::abs(std::nextafter(reference, 0.0) - reference);
  return std::abs(value - reference) / ulp;
}

TEST(BatchLog, IsStdLogWithinFourUlpForEveryBatchLength) {
  std::mt19937_64 rng(5);
  // ln(a'/h) for h from h_min a' to h_cut a' (1e-3 to 0.5), and beyond.
  std::uniform_real_distribution<double> exponent(-1.0, 4.0);
  double worst = 0.0;
  for (std::size_t n = 0; n <= 17; ++n) {
    for (int round = 0; round < 200; ++round) {
      std::vector<double> x(n + 1, -1.0), y(n + 1, -7.0);
      for (std::size_t s = 0; s < n; ++s) x[s] = std::pow(10.0, exponent(rng));
      engine::log_batch(x.data(), y.data(), n);
      for (std::size_t s = 0; s < n; ++s) {
        const double reference = std::log(x[s]);
        worst = std::max(worst, ulps_apart(y[s], reference));
        ASSERT_LE(ulps_apart(y[s], reference), 4.0) << "ln(" << x[s] << ") in a batch of " << n;
      }
      // Nothing beyond the batch is computed into y.
      if (n % 2 == 0) {
        EXPECT_EQ(y[n], -7.0);
      }
    }
  }
  EXPECT_LE(worst, 4.0);
  // Exact where the logarithm is exact.
  double one[2] = {1.0, 1.0}, zero[2] = {-1.0, -1.0};
  engine::log_batch(one, zero, 1);
  EXPECT_EQ(zero[0], 0.0);
}

// log_as_batch(x) is what log_batch gives for x in either lane, whatever the other lane holds.
TEST(BatchLog, OneValueIsEitherLaneOfTheBatch) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> exponent(-1.0, 4.0);
  for (int round = 0; round < 20000; ++round) {
    const double x = std::pow(10.0, exponent(rng)), other = std::pow(10.0, exponent(rng));
    double first[2] = {x, other}, second[2] = {other, x}, y1[2] = {}, y2[2] = {};
    engine::log_batch(first, y1, 2);
    engine::log_batch(second, y2, 2);
    const double one = engine::log_as_batch(x);
    ASSERT_EQ(y1[0], one) << "ln(" << x << ") beside " << other;
    ASSERT_EQ(y2[1], one) << "ln(" << x << ") beside " << other;
  }
}

TEST(Lubrication, RegimeNamesWhereTheGapLiesAndGivesTheOnePairResistances) {
  engine::LubricationModel m{0.1, 0.5, 1e-3};
  const auto c = engine::pair_constants(1.0, 1.4, m);
  struct Case {
    double h;
    engine::LubricationRegime regime;
  };
  for (const Case& k :
       {Case{0.6, engine::LubricationRegime::none},
        Case{0.5 + 1e-12, engine::LubricationRegime::none},
        Case{0.3, engine::LubricationRegime::gap}, Case{2e-3, engine::LubricationRegime::gap},
        Case{1e-3, engine::LubricationRegime::floor},
        Case{-0.01, engine::LubricationRegime::floor}}) {
    double xa = 0.0, ya = 0.0, arg = 0.0, xa1 = 0.0, ya1 = 0.0;
    EXPECT_EQ(engine::lubrication_regime(c, k.h, xa, ya, arg), k.regime) << "h = " << k.h;
    const bool on = engine::lubrication_resistances(c, k.h, xa1, ya1);
    EXPECT_EQ(on, k.regime != engine::LubricationRegime::none);
    if (k.regime == engine::LubricationRegime::gap) {
      EXPECT_EQ(arg, c.a_min / k.h);
      ya = c.shear_prefactor * engine::log_as_batch(arg);
    }
    if (on) {
      EXPECT_EQ(xa, xa1);
      EXPECT_EQ(ya, ya1);
    }
  }
}

// A lattice of spheres with gaps spread over the lubrication range, some touching, moving and
// spinning across a sheared box: the lubrication force the pair loop records for each pair is
// the one-pair kernel's, to the bit.
TEST(Lubrication, PairLoopAppliesTheOnePairKernel) {
  engine::Parameters p;
  p.contact.friction = 0.5;
  const double L = 13.5;
  std::vector<testing_support::Sphere> s;
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2), speed(-0.05, 0.05);
  for (int a = 0; a < 5; ++a)
    for (int b = 0; b < 5; ++b)
      for (int c = 0; c < 5; ++c) {
        testing_support::Sphere q;
        q.radius = (a + b + c) % 2 ? 1.1 : 1.0;
        q.position = {2.7 * a + 1.0 + jitter(rng), 2.7 * b + 1.0 + jitter(rng),
                      2.7 * c + 1.0 + jitter(rng)};
        q.velocity = {speed(rng), speed(rng), speed(rng)};
        q.omega = {speed(rng), speed(rng), speed(rng)};
        s.push_back(q);
      }
  engine::ParticleStore store = testing_support::make_store(s, 1.0);
  engine::LeesEdwardsBox box(L, 0.05);
  box.set_strain(0.3);
  const engine::LubricationModel m{p.fluid.viscosity, p.lubrication.h_cut, p.lubrication.h_min};
  engine::PairList pairs;
  pairs.build(store, box, engine::PairCutoff{m.h_cut, 0.2}, 1.1);
  engine::ForceCompute forces(p);
  forces.compute(store, pairs, box, engine::Activity{}, 0.0, 1e-4, 0.0, /*detail=*/true);
  const auto& pf = forces.pair_forces();
  int gaps = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!(pf.state[k] & engine::kPairLubrication) || (pf.state[k] & engine::kPairContact)) continue;
    const std::uint32_t i = pairs.first()[k], j = pairs.second()[k];
    const engine::PairImage img = box.minimum_image(store.position[i], store.position[j]);
    const auto c = engine::pair_constants(store.radius[i], store.radius[j], m);
    const auto g = engine::pair_geometry(img.r, norm2(img.r), c);
    const Vec3 du = engine::surface_velocity_difference(
        g, box.velocity_difference(store.velocity[i], store.velocity[j], img.y_image),
        store.omega[i], store.omega[j]);
    engine::LubricationForce f;
    ASSERT_TRUE(engine::lubrication_force(c, g, du, f));
    const Vec3 expected = f.squeeze + f.shear;
    ASSERT_GT(norm(expected), 0.0);
    EXPECT_EQ(pf.hydro[k].x, expected.x) << "pair " << k;
    EXPECT_EQ(pf.hydro[k].y, expected.y) << "pair " << k;
    EXPECT_EQ(pf.hydro[k].z, expected.z) << "pair " << k;
    ++gaps;
  }
  EXPECT_GT(gaps, 50);
}

}  // namespace
}  // namespace densa
