// The two contact counts (docs/model.md, "Stress and observables"): z and n_fc count every
// contact (n_fc only with friction), z_nonsliding only the contacts under the Coulomb limit, on a
// hand-built configuration whose sliding and non-sliding contacts are known from the step.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

#include "engine/observables/thermo.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Vec3;

// Five unit spheres: pairs (0, 1) and (2, 3) touching with overlap 0.005 along x, sphere 4 alone.
// In each pair the first sphere slides along y, slowly in the first pair and fast in the second.
// With mu_p = 0.5 the Coulomb limit is mu_p k_n delta = 25; one step of dt = 1e-3 stretches the
// springs to k_t dt |du_t| = 1 (0.1 per unit time) and 50 (5): the second pair slides.
std::unique_ptr<engine::Simulation> two_contacts_one_sliding(double friction) {
  engine::Parameters p;
  p.shear.rate = 0.0;
  p.lubrication.enabled = false;
  p.contact.friction = friction;
  p.run.dt = 1e-3;
  const double d = 2.0 - 0.005, L = 30.0;
  std::vector<testing_support::Sphere> s(5);
  s[0].position = {5.0, 5.0, 5.0};
  s[1].position = {5.0 + d, 5.0, 5.0};
  s[2].position = {5.0, 15.0, 15.0};
  s[3].position = {5.0 + d, 15.0, 15.0};
  s[4].position = {20.0, 25.0, 25.0};
  s[0].velocity = {0.0, 0.1, 0.0};
  s[2].velocity = {0.0, 5.0, 0.0};
  auto sim = testing_support::make_sim(p, s, L);
  sim->step();
  return sim;
}

TEST(ContactConventions, NonslidingCountExcludesTheContactAtTheCoulombLimit) {
  const auto sim = two_contacts_one_sliding(0.5);
  const auto th = engine::compute_thermo(*sim);
  EXPECT_DOUBLE_EQ(th.z, 2.0 * 2 / 5);             // two contacts, five spheres
  EXPECT_DOUBLE_EQ(th.n_fc, 2.0 * 2 / 5);          // every contact of frictional spheres
  EXPECT_DOUBLE_EQ(th.z_nonsliding, 2.0 * 1 / 5);  // the slow pair only
  EXPECT_DOUBLE_EQ(th.sliding_fraction, 0.5);
  // The sliding spring sits on the limit, the other well inside it.
  const auto& pf = sim->forces().pair_forces();
  int sliding = 0;
  for (std::size_t k = 0; k < sim->pairs().size(); ++k) {
    if (!(pf.state[k] & engine::kPairContact)) continue;
    const auto c = sim->forces().contact_forces(sim->particles(), sim->pairs(), sim->box(), k);
    const double ratio = norm(c.tangential) / (0.5 * norm(c.normal));
    if (pf.state[k] & engine::kPairSliding) {
      ++sliding;
      EXPECT_NEAR(ratio, 1.0, 1e-12);
    } else {
      EXPECT_LT(ratio, 0.1);
    }
  }
  EXPECT_EQ(sliding, 1);
}

TEST(ContactConventions, FrictionlessContactsHoldNoTangentialConstraint) {
  const auto th = engine::compute_thermo(*two_contacts_one_sliding(0.0));
  EXPECT_DOUBLE_EQ(th.z, 2.0 * 2 / 5);
  EXPECT_EQ(th.n_fc, 0.0);
  EXPECT_EQ(th.z_nonsliding, 0.0);
}

TEST(ContactConventions, RunWritesTheNonslidingCountAndItsSteadyValue) {
  const testing_support::ScratchDir dir("densa_conventions_");
  const auto cfg = dir.path / "config.toml";
  std::ofstream(cfg) << "[system]\nn = 300\nphi = 0.55\n[shear]\nstrain = 0.004\n"
                        "[output]\nthermo_every = 0.001\n";
  const auto out = dir.path / "out";
  const auto r = testing_support::run_densa("run " + cfg.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(out / "thermo.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_NE(header.find(",n_fc,z_nonsliding,"), std::string::npos) << header;
  const auto summary = nlohmann::json::parse(testing_support::read_file(out / "summary.json"));
  const auto& steady = summary.at("steady");
  ASSERT_TRUE(steady.contains("z_nonsliding"));
  const double z = steady.at("z").at("mean").get<double>();
  const double nonsliding = steady.at("z_nonsliding").at("mean").get<double>();
  EXPECT_GT(z, 0.0);
  EXPECT_GE(nonsliding, 0.0);
  EXPECT_LE(nonsliding, z);
  EXPECT_NE(r.output.find("z_nonsliding"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace densa
