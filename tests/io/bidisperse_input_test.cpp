// The two sphere sizes as the config gives them (docs/model.md "Particles and flow"):
// `system.radii` is [small, large] and `system.fractions` their number fractions, which must
// sum to 1; anything else is refused naming the key, not rescaled or reordered.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/errors.hpp"
#include "engine/simulation.hpp"
#include "io/config.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/scratch_dir.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    io::parse_config(text, "test.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(BidisperseInput, FractionsThatDoNotSumToOneAreRefusedWithTheirSum) {
  const std::string e = error_of("[system]\nn = 10\nfractions = [0.3, 0.3]\n");
  EXPECT_NE(e.find("system.fractions"), std::string::npos) << e;
  EXPECT_NE(e.find("test.toml line 3"), std::string::npos) << e;
  EXPECT_NE(e.find("sum 0.6"), std::string::npos) << e;
  const std::string s = error_of("", {"system.fractions=[3, 1]"});
  EXPECT_NE(s.find("--set system.fractions"), std::string::npos) << s;
  EXPECT_NE(s.find("sum 4"), std::string::npos) << s;
  EXPECT_NE(error_of("", {"system.fractions=[1.2, -0.2]"}).find("non-negative"), std::string::npos);
}

TEST(BidisperseInput, FractionsThatSumToOneAreTakenAsGiven) {
  for (const auto& [text, small] : std::vector<std::pair<std::string, double>>{
           {"[0.25, 0.75]", 0.25}, {"[1, 0]", 1.0}, {"[0, 1]", 0.0}, {"[0.1, 0.9]", 0.1}}) {
    const auto p = io::parse_config("[system]\nfractions = " + text + "\n", "t", {});
    EXPECT_DOUBLE_EQ(p.system.fraction_small, small) << text;
    // What a run writes back (config.toml, the checkpoint) reads again.
    const auto q = io::parse_config(io::config_to_toml(p), "roundtrip", {});
    EXPECT_EQ(io::config_to_json(p), io::config_to_json(q)) << text;
  }
}

TEST(BidisperseInput, RadiiAreSmallThenLarge) {
  engine::Parameters p;
  p.system.n = 200;
  p.system.radius_small = 1.4;
  p.system.radius_large = 1.0;
  try {
    engine::Simulation::validate(p);
    ADD_FAILURE() << "radii [1.4, 1.0] accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("system.radii"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[small, large]"), std::string::npos) << e.what();
  }
  p.system.radius_small = p.system.radius_large = 1.2;  // one size
  EXPECT_NO_THROW(engine::Simulation::validate(p));
}

TEST(BidisperseInput, RunRefusesBothWithCode2AndWritesNothing) {
  const testing_support::ScratchDir dir("bidisperse_");
  const fs::path cfg = dir.path / "c.toml";
  std::ofstream(cfg) << "[system]\nn = 100\n[shear]\nstrain = 0.001\n";
  const fs::path out = dir.path / "out";
  for (const std::string set : {"system.fractions=[0.3,0.3]", "system.radii=[1.4,1.0]"}) {
    const auto r = testing_support::run_densa("run " + cfg.string() + " --out " + out.string() +
                                              " --set " + set);
    EXPECT_EQ(r.code, 2) << set << ": " << r.output;
    EXPECT_NE(r.output.find(set.substr(0, set.find('='))), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << set;
  }
}

}  // namespace
}  // namespace densa
