// The engine's one radius, mass and moment of inertia per size class
// (engine/state/size_classes.hpp): taken from the store, and a store that gives a class two of any
// of them is refused, naming the class and the quantity.
#include <gtest/gtest.h>

#include <string>

#include "engine/errors.hpp"
#include "engine/state/size_classes.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using testing_support::make_store;
using testing_support::Sphere;

engine::ParticleStore three_spheres() {
  // Two small (class 0), one large (class 1), density 2.
  return make_store({Sphere{{1, 1, 1}, 1.0}, Sphere{{4, 1, 1}, 1.4}, Sphere{{7, 1, 1}, 1.0}}, 2.0);
}

TEST(SizeClasses, AreTheStoresValuesPerClass) {
  const engine::ParticleStore s = three_spheres();
  const engine::SizeClasses c = engine::size_classes_of(s);
  ASSERT_EQ(s.type[0], 0);
  ASSERT_EQ(s.type[1], 1);
  EXPECT_TRUE(c.present[0]);
  EXPECT_TRUE(c.present[1]);
  EXPECT_EQ(c.radius[0], 1.0);
  EXPECT_EQ(c.radius[1], 1.4);
  EXPECT_EQ(c.mass[0], s.mass[0]);
  EXPECT_EQ(c.mass[1], s.mass[1]);
  EXPECT_EQ(c.inertia[0], s.inertia[2]);
  EXPECT_EQ(c.inertia[1], s.inertia[1]);
  // m = 4/3 pi rho a^3, I = 2/5 m a^2 (docs/model.md, "Particles and flow")
  EXPECT_DOUBLE_EQ(c.mass[1], 4.0 / 3.0 * M_PI * 2.0 * 1.4 * 1.4 * 1.4);
  EXPECT_DOUBLE_EQ(c.inertia[1], 0.4 * c.mass[1] * 1.4 * 1.4);
}

TEST(SizeClasses, AnEmptyClassKeepsUnitValues) {
  const engine::ParticleStore s = make_store({Sphere{{1, 1, 1}, 1.0}, Sphere{{4, 1, 1}, 1.0}}, 1.0);
  const engine::SizeClasses c = engine::size_classes_of(s);
  EXPECT_TRUE(c.present[0]);
  EXPECT_FALSE(c.present[1]);
  EXPECT_EQ(c.radius[1], 1.0);
  EXPECT_EQ(c.mass[1], 1.0);
  EXPECT_EQ(c.inertia[1], 1.0);
}

std::string refusal(const engine::ParticleStore& s) {
  try {
    engine::size_classes_of(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(SizeClasses, TwoValuesInOneClassAreRefusedByName) {
  {
    engine::ParticleStore s = three_spheres();
    s.mass[2] *= 1.5;
    const std::string what = refusal(s);
    EXPECT_NE(what.find("size class 0 have two masses"), std::string::npos) << what;
  }
  {
    engine::ParticleStore s = three_spheres();
    s.inertia[2] *= 0.5;
    const std::string what = refusal(s);
    EXPECT_NE(what.find("size class 0 have two moments of inertia"), std::string::npos) << what;
  }
  {
    engine::ParticleStore s = three_spheres();
    s.radius[2] = 1.2;
    const std::string what = refusal(s);
    EXPECT_NE(what.find("size class 0 have two radii (1 and 1.2)"), std::string::npos) << what;
  }
  {
    engine::ParticleStore s = three_spheres();
    s.type[2] = 1;  // a small sphere labelled large
    const std::string what = refusal(s);
    EXPECT_NE(what.find("size class 1 have two radii (1.4 and 1)"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace densa
