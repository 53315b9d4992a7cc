// Lees–Edwards box (docs/model.md, "Particles and flow"): offset 0 and L are plain periodic, the
// minimum image matches a brute-force search over images, velocity jumps across the y boundary, and
// a particle crossing the boundary keeps its non-affine velocity.
#include <gtest/gtest.h>

#include <random>

#include "engine/state/lees_edwards_box.hpp"

namespace densa {
namespace {

using engine::LeesEdwardsBox;
using engine::Vec3;

Vec3 periodic_minimum_image(Vec3 d, double L) {
  d.x -= L * std::nearbyint(d.x / L);
  d.y -= L * std::nearbyint(d.y / L);
  d.z -= L * std::nearbyint(d.z / L);
  return d;
}

// Shortest r_i - (r_j + image) over images (nx, ny, nz) in [-2, 2]^3 with LE offsets.
Vec3 brute_force_image(const Vec3& ri, const Vec3& rj, double L, double offset, int* ny_out) {
  Vec3 best{1e300, 0, 0};
  for (int nx = -2; nx <= 2; ++nx)
    for (int ny = -2; ny <= 2; ++ny)
      for (int nz = -2; nz <= 2; ++nz) {
        const Vec3 img{rj.x + nx * L + ny * offset, rj.y + ny * L, rj.z + nz * L};
        const Vec3 d = ri - img;
        if (norm2(d) < norm2(best)) {
          best = d;
          *ny_out = ny;
        }
      }
  return best;
}

TEST(LeesEdwards, ZeroOffsetAndFullOffsetArePlainPeriodic) {
  const double L = 10.0;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, L);
  LeesEdwardsBox zero(L, 0.1), full(L, 0.1);
  zero.set_strain(0.0);
  full.set_strain(1.0);  // offset = L mod L = 0
  EXPECT_NEAR(full.offset(), 0.0, 1e-12);
  for (int k = 0; k < 1000; ++k) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
    const Vec3 expect = periodic_minimum_image(a - b, L);
    EXPECT_NEAR(norm(zero.minimum_image(a, b).r - expect), 0.0, 1e-12);
    EXPECT_NEAR(norm(full.minimum_image(a, b).r - expect), 0.0, 1e-9);
  }
}

TEST(LeesEdwards, MinimumImageMatchesBruteForceAtAnyOffset) {
  const double L = 10.0;
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0, L);
  for (double strain : {0.1, 0.37, 0.5, 0.81, 1.93}) {
    LeesEdwardsBox box(L, 1e-3);
    box.set_strain(strain);
    for (int k = 0; k < 1000; ++k) {
      const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
      int ny = 0;
      const Vec3 expect = brute_force_image(a, b, L, box.offset(), &ny);
      const auto got = box.minimum_image(a, b);
      // Only pairs closer than L/2 are guaranteed (interaction ranges are far below it).
      if (norm(expect) < 0.45 * L) {
        EXPECT_NEAR(norm(got.r - expect), 0.0, 1e-9) << "strain " << strain;
        EXPECT_EQ(got.y_image, ny);
      }
    }
  }
}

TEST(LeesEdwards, VelocityDifferenceAcrossTheBoundaryIncludesTheImageVelocity) {
  const double L = 10.0, rate = 0.2;
  LeesEdwardsBox box(L, rate);
  box.set_strain(0.3);
  // i near the top, j near the bottom: j's nearest image is the one above (y + L).
  const Vec3 ri{5, 9.8, 5}, rj{5 - box.offset() + 0.1, 0.1, 5};
  const auto img = box.minimum_image(ri, rj);
  ASSERT_EQ(img.y_image, 1);
  EXPECT_NEAR(img.r.y, -0.3, 1e-12);
  // Both moving with the flow: the relative velocity is the affine rate * r_y.
  const Vec3 ui{rate * ri.y, 0, 0}, uj{rate * rj.y, 0, 0};
  const Vec3 du = box.velocity_difference(ui, uj, img.y_image);
  EXPECT_NEAR(du.x, rate * img.r.y, 1e-12);
  EXPECT_NEAR(du.y, 0.0, 1e-15);
}

TEST(LeesEdwards, CrossingTheBoundaryKeepsTheNonAffineVelocity) {
  const double L = 10.0, rate = 0.2;
  LeesEdwardsBox box(L, rate);
  box.set_strain(0.45);
  for (double y : {10.05, -0.05}) {
    Vec3 r{3.0, y, 4.0}, u{rate * y + 0.01, 0.02, -0.03};
    const double nonaffine_before = u.x - rate * r.y;
    const Vec3 before = r;
    box.wrap(r, u);
    EXPECT_GE(r.y, 0.0);
    EXPECT_LT(r.y, L);
    EXPECT_NEAR(u.x - rate * r.y, nonaffine_before, 1e-12);
    EXPECT_NEAR(u.y, 0.02, 0.0);
    // The wrapped position is an image of the old one: zero minimum-image distance.
    EXPECT_NEAR(norm(box.minimum_image(r, before).r), 0.0, 1e-9);
    // x shifted by the offset (mod L)
    const double dx = std::fmod(r.x - before.x + (y > 0 ? box.offset() : -box.offset()) + 3 * L, L);
    EXPECT_NEAR(std::min(dx, L - dx), 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace densa
