// The stress (docs/model.md, "Stress and observables") on hand-built configurations of unequal
// spheres, against virials computed by hand: component [a][b] = -(1/V) sum r_a F_b, with
// r the separation from j to i and F the pair force on i; and the one-body stresslet
// (1/V) sum (20/3) pi eta a^3 E.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/observables/stress.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Vec3;

constexpr double kAi = 1.0, kAj = 1.4, kL = 30.0, kV = kL * kL * kL;

// Sphere `first` (radius a_i) at r_j + d n, sphere 1 - first (a_j) at r_j.
std::vector<testing_support::Sphere> pair(const Vec3& n, double d, int first = 0) {
  std::vector<testing_support::Sphere> s(2);
  const Vec3 rj{15.0, 15.0, 15.0};
  s[static_cast<std::size_t>(first)].position = rj + d * n;
  s[static_cast<std::size_t>(first)].radius = kAi;
  s[static_cast<std::size_t>(1 - first)].position = rj;
  s[static_cast<std::size_t>(1 - first)].radius = kAj;
  return s;
}

void expect_tensor(const engine::Tensor3& got, const double (&want)[3][3], double tol,
                   const char* what) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(got(a, b), want[a][b], tol) << what << a << b;
}

TEST(StressVirial, ContactStressWithATangentialSpringIsMinusRTimesF) {
  engine::Parameters p;
  p.shear.rate = 0.0;
  p.lubrication.enabled = false;
  const double delta = 0.01, d = kAi + kAj - delta;
  for (int first : {0, 1}) {  // either sphere first in the store: the same stress
    auto sim = testing_support::make_sim(p, pair(Vec3{1, 0, 0}, d, first), kL);
    ASSERT_EQ(sim->pairs().size(), 1u);
    // The spring as seen from the pair's i (first in the list): xi = (0, 1e-4, 2e-4) for the
    // a_i sphere, its opposite for the a_j sphere, so that the force on the a_i sphere is
    // k_n delta x - k_t xi = (100, -1, -2) either way.
    const bool ai_is_i = sim->particles().radius[sim->pairs().first()[0]] == kAi;
    sim->pairs().history()[0] = (ai_is_i ? 1.0 : -1.0) * Vec3{0.0, 1e-4, 2e-4};
    sim->refresh();
    const auto st = engine::compute_stress(*sim);
    // r = d x, F = (100, -1, -2): only the x row, -(1/V) d F_b.
    const double want[3][3] = {{-d * 100.0 / kV, d / kV, 2.0 * d / kV}, {0, 0, 0}, {0, 0, 0}};
    expect_tensor(st.contact, want, 1e-15, first ? "contact, swapped " : "contact ");
    const double zero[3][3] = {};
    expect_tensor(st.hydro, zero, 0.0, "hydro ");
  }
}

TEST(StressVirial, LubricationStressOfASqueezedAndShearedPair) {
  engine::Parameters p;
  p.shear.rate = 0.0;
  const double eta = p.fluid.viscosity, h = 0.02, d = kAi + kAj + h;
  const Vec3 n{0.6, 0.8, 0.0}, t{-0.8, 0.6, 0.0};
  const double un = -0.05, ut = 0.3;  // approaching, and sliding along t
  for (int first : {0, 1}) {
    auto spheres = pair(n, d, first);
    spheres[static_cast<std::size_t>(first)].velocity = un * n + ut * t;
    auto sim = testing_support::make_sim(p, spheres, kL);
    const auto st = engine::compute_stress(*sim);
    // The resistances (Jeffrey & Onishi's leading terms, lambda = 1.4, a' = 1):
    // X_A = 6 pi eta a_i 2 l^2/(1+l)^3 / xi, xi = 2h/(a_i+a_j); Y_A = 6 pi eta a_i g2 ln(1/h).
    const double l = kAj / kAi, xi = 2.0 * h / (kAi + kAj);
    const double xa = 6.0 * M_PI * eta * kAi * 2.0 * l * l / std::pow(1.0 + l, 3) / xi;
    const double ya = 6.0 * M_PI * eta * kAi * 4.0 / 15.0 * l * (2.0 + l + 2.0 * l * l) /
                      std::pow(1.0 + l, 3) * std::log(1.0 / h);
    // F on the a_i sphere = -xa un n - ya ut t, r = d n:
    // sigma = (d/V) (xa un n(x)n + ya ut n(x)t), n(x)n = [[9, 12], [12, 16]]/25,
    // n(x)t = [[-12, 9], [-16, 12]]/25.
    const double s = d / kV / 25.0, A = xa * un, B = ya * ut;
    const double want[3][3] = {{s * (9 * A - 12 * B), s * (12 * A + 9 * B), 0},
                               {s * (12 * A - 16 * B), s * (16 * A + 12 * B), 0},
                               {0, 0, 0}};
    expect_tensor(st.hydro, want, 1e-12 * std::abs(s * xa), first ? "hydro, swapped " : "hydro ");
    EXPECT_NE(want[0][1], want[1][0]);  // the shear part makes it asymmetric: the order matters
    const double zero[3][3] = {};
    expect_tensor(st.contact, zero, 0.0, "contact ");
  }
}

TEST(StressVirial, DragStressletIsTheEinsteinTermWhateverTheMotion) {
  // Three spheres of two sizes, one pair touching, moving off the flow: the one-body stresslet
  // depends only on the radii and the rate, (1/V) (20/3) pi eta sum a^3 (rate/2) in xy and yx.
  engine::Parameters p;
  p.shear.rate = 2e-3;
  std::vector<testing_support::Sphere> s(3);
  s[0].position = {5, 5, 5};
  s[1].position = {5 + 2.39, 5, 5};
  s[1].radius = 1.4;
  s[2].position = {20, 12, 8};
  s[0].velocity = {0.1, -0.2, 0.05};
  s[2].omega = {0.3, 0, 0};
  auto sim = testing_support::make_sim(p, s, kL);
  const auto st = engine::compute_stress(*sim);
  const double sum_a3 = 1.0 + 1.4 * 1.4 * 1.4 + 1.0;  // 4.744
  const double xy = (20.0 / 3.0) * M_PI * p.fluid.viscosity * sum_a3 * 1e-3 / kV;
  EXPECT_NEAR(xy, 3.67993e-7, 1e-12);
  const double want[3][3] = {{0, xy, 0}, {xy, 0, 0}, {0, 0, 0}};
  expect_tensor(st.drag, want, 1e-20, "drag ");
}

}  // namespace
}  // namespace densa
