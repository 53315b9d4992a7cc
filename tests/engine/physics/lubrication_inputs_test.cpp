// The lubrication inputs the model accepts (docs/model.md, "Forces"): 0 < h_min < h_cut <= 1.
// Beyond h_cut = 1 the shear resistance ~ ln(a'/h) would be negative for gaps h > a', and the
// pair would put energy in; such inputs are refused, naming the key, with exit code 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/errors.hpp"
#include "engine/physics/pair_kernels.hpp"
#include "engine/simulation.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/scratch_dir.hpp"

namespace densa {
namespace {

using engine::Vec3;

void expect_refused(double h_cut, double h_min, const std::string& key) {
  engine::Parameters p;
  p.lubrication.h_cut = h_cut;
  p.lubrication.h_min = h_min;
  try {
    engine::Simulation::validate(p);
    ADD_FAILURE() << "accepted h_cut = " << h_cut << ", h_min = " << h_min;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(LubricationInputs, CutoffBeyondTheSmallerRadiusIsRefused) {
  expect_refused(1.5, 1e-3, "lubrication.h_cut");
  expect_refused(1.0 + 1e-12, 1e-3, "lubrication.h_cut");
  expect_refused(0.5, 0.5, "lubrication.h_min");
  expect_refused(0.5, 0.7, "lubrication.h_min");
  expect_refused(0.5, 0.0, "lubrication.h_min");
  expect_refused(0.0, 1e-3, "lubrication.h_cut");
  for (const auto& [h_cut, h_min] :
       {std::pair{1.0, 1e-3}, {1.0, 0.999}, {0.5, 1e-3}, {1e-2, 1e-6}}) {
    engine::Parameters p;
    p.lubrication.h_cut = h_cut;
    p.lubrication.h_min = h_min;
    EXPECT_NO_THROW(engine::Simulation::validate(p)) << h_cut << " " << h_min;
  }
}

TEST(LubricationInputs, RunRefusesTheCutoffWithCode2NamingTheKey) {
  const testing_support::ScratchDir dir("densa_lubrication_inputs_");
  const auto cfg = dir.path / "config.toml";
  std::ofstream(cfg) << "[system]\nn = 200\n[lubrication]\nh_cut = 1.2\n";
  const auto out = dir.path / "out";
  const auto r = testing_support::run_densa("run " + cfg.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("lubrication.h_cut must be <= 1"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(LubricationInputs, ShearResistanceIsNegativeOnlyBeyondTheAllowedCutoff) {
  // Why the bound: the kernel's Y_A at a gap of 1.2 a' with a cutoff of 1.5 is negative, and the
  // sliding pair's power F.du = -Y_A |du_t|^2 positive. At h <= a' it is >= 0.
  const engine::LubricationModel wide{0.1, 1.5, 1e-3};
  const auto c = engine::pair_constants(1.0, 1.4, wide);
  double xa = 0.0, ya = 0.0;
  ASSERT_TRUE(engine::lubrication_resistances(c, 1.2, xa, ya));
  EXPECT_LT(ya, 0.0);
  const auto g = engine::pair_geometry(Vec3{2.4 + 1.2, 0, 0}, 1.0, 1.4);
  engine::LubricationForce f;
  ASSERT_TRUE(engine::lubrication_force(c, g, Vec3{0, 1, 0}, f));
  EXPECT_GT(dot(f.squeeze + f.shear, Vec3{0, 1, 0}), 0.0);
  ASSERT_TRUE(engine::lubrication_resistances(c, 1.0, xa, ya));
  EXPECT_GE(ya, 0.0);
}

}  // namespace
}  // namespace densa
