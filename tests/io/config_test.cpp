// The TOML config (README, "Configuration"): defaults, overrides, and errors naming the key and the
// line.
#include <gtest/gtest.h>

#include "engine/errors.hpp"
#include "io/config.hpp"
#include "io/config_key_table.hpp"

namespace densa {
namespace {

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    io::parse_config(text, "test.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, EveryKeyHasADefault) {
  const auto p = io::parse_config("", "empty", {});
  EXPECT_EQ(p.system.n, 1000);
  EXPECT_DOUBLE_EQ(p.system.radius_large, 1.4);
  EXPECT_DOUBLE_EQ(p.fluid.viscosity, 0.1);
  EXPECT_DOUBLE_EQ(p.shear.rate, 1e-3);
  EXPECT_TRUE(p.lubrication.enabled);
}

TEST(Config, ReadsSectionsArraysAndIntegersAsNumbers) {
  const auto p = io::parse_config(
      "[system]\nn = 64\nphi = 0.5\nradii = [1, 2]\nfractions = [0.75, 0.25]\n[contact]\nkn = 100\n"
      "[active]\nphase = \"synchronous\"\n",
      "t", {});
  EXPECT_EQ(p.system.n, 64);
  EXPECT_DOUBLE_EQ(p.system.radius_large, 2.0);
  EXPECT_DOUBLE_EQ(p.system.fraction_small, 0.75);
  EXPECT_DOUBLE_EQ(p.contact.kn, 100.0);
  EXPECT_EQ(p.active.phase, "synchronous");
}

TEST(Config, UnknownKeyIsNamedWithItsLine) {
  const auto e = error_of("[system]\nn = 10\nphii = 0.5\n");
  EXPECT_NE(e.find("system.phii"), std::string::npos) << e;
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
}

TEST(Config, UnknownSectionAndWrongTypeAreNamed) {
  EXPECT_NE(error_of("[sytem]\nn = 1\n").find("[sytem]"), std::string::npos);
  const auto e = error_of("[system]\nn = \"many\"\n");
  EXPECT_NE(e.find("system.n"), std::string::npos) << e;
  EXPECT_NE(e.find("integer"), std::string::npos) << e;
  EXPECT_NE(error_of("[system]\nradii = [1]\n").find("system.radii"), std::string::npos);
  EXPECT_NE(error_of("n = 3\n").find("not a section"), std::string::npos);
}

TEST(Config, SyntaxErrorNamesTheLine) {
  const auto e = error_of("[system]\nn = = 3\n");
  EXPECT_NE(e.find("test.toml line 2"), std::string::npos) << e;
}

TEST(Config, SetOverridesApplyInOrderAndAreChecked) {
  const auto p = io::parse_config("[system]\nn = 10\n", "t",
                                  {"system.n=20", "active.phase=synchronous", "system.n=30",
                                   "lubrication.enabled=false", "system.radii=[1.0, 1.2]"});
  EXPECT_EQ(p.system.n, 30);
  EXPECT_EQ(p.active.phase, "synchronous");
  EXPECT_FALSE(p.lubrication.enabled);
  EXPECT_DOUBLE_EQ(p.system.radius_large, 1.2);
  EXPECT_NE(error_of("", {"system.nn=3"}).find("system.nn"), std::string::npos);
  EXPECT_NE(error_of("", {"systemn=3"}).find("section.key=value"), std::string::npos);
  EXPECT_NE(error_of("", {"system.n=abc"}).find("system.n"), std::string::npos);
}

TEST(Config, RoundTripsThroughTomlAndJson) {
  auto p = io::parse_config("[system]\nn = 77\nphi = 0.333\n[active]\nforce = 0.75\n", "t", {});
  const auto text = io::config_to_toml(p);
  const auto q = io::parse_config(text, "roundtrip", {});
  EXPECT_EQ(io::config_to_json(p), io::config_to_json(q));
  EXPECT_EQ(io::physics_hash(p), io::physics_hash(q));
  p.shear.strain = 99;  // the run length is not physics
  EXPECT_EQ(io::physics_hash(p), io::physics_hash(q));
  p.contact.kn = 5;
  EXPECT_NE(io::physics_hash(p), io::physics_hash(q));
}

// config.toml is what a resumed run and every run of a sweep read back: each key of the table,
// set away from its default, comes back from it.
TEST(Config, EveryKeyOfTheTableRoundTripsThroughToml) {
  engine::Parameters p;
  for (const auto& k : io::config_table::keys()) {
    void* f = k.field(p);
    switch (k.kind) {
      case io::config_table::Kind::integer:
        *static_cast<std::int64_t*>(f) += 3;
        break;
      case io::config_table::Kind::real:
        *static_cast<double*>(f) += 0.375;
        break;
      case io::config_table::Kind::boolean:
        *static_cast<bool*>(f) = !*static_cast<bool*>(f);
        break;
      case io::config_table::Kind::string:
        *static_cast<std::string*>(f) += "_x";
        break;
      case io::config_table::Kind::pair: {
        auto* r = static_cast<io::config_table::PairRef*>(f);
        *r->a += 0.125;
        *r->b += 0.25;
        break;
      }
    }
  }
  const auto q = io::parse_config(io::config_to_toml(p), "roundtrip", {});
  EXPECT_EQ(io::config_to_json(q), io::config_to_json(p));
  for (const auto& k : io::config_table::keys())
    EXPECT_EQ(io::config_to_json(q)[k.section][k.name], io::config_to_json(p)[k.section][k.name])
        << k.section << "." << k.name;
}

}  // namespace
}  // namespace densa
