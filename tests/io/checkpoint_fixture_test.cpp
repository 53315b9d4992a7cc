// A checkpoint of format version 2 (tests/data/checkpoint_format2_active_n30.bin, written by
// `densa run tests/data/checkpoint_format2_active_n30.toml --threads 1` with the format 2 writer)
// is read and its run goes on. Its header holds the physics hash of the config it was written with
// (io/checkpoint_format.cpp): a physics key added to io/config_key_table.cpp changes the hash of
// that config, and checkpoint_physics_hash must leave the key out for the files written before it,
// or every run written before stops resuming ("config hash mismatch"). The format 1 file is read
// by tests/engine/state/unwrapped_positions_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "engine/simulation.hpp"
#include "engine/state/time_step.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"

namespace densa {
namespace {

using engine::Vec3;

const std::filesystem::path kData = std::filesystem::path(DENSA_SOURCE_DIR) / "tests/data";

TEST(CheckpointFixture, AFormatTwoCheckpointIsReadWithItsConfigAndItsRunGoesOn) {
  const io::LoadedCheckpoint loaded =
      io::read_checkpoint(kData / "checkpoint_format2_active_n30.bin");
  engine::Simulation& sim = *loaded.sim;
  // The physics of the .toml beside it (the checkpoint's config also fixes run.dt to the step
  // the run took).
  const engine::Parameters written =
      io::load_config((kData / "checkpoint_format2_active_n30.toml").string(), {});
  EXPECT_EQ(sim.params().system.n, written.system.n);
  EXPECT_EQ(sim.params().system.seed, written.system.seed);
  EXPECT_EQ(sim.params().active.fraction, written.active.fraction);
  EXPECT_EQ(sim.params().active.persistence, written.active.persistence);
  EXPECT_EQ(sim.dt(), engine::default_time_step(written));
  // Written at the end of the run, strain 0.05 (2500 steps of dt = 2e-3 at rate 0.01).
  EXPECT_EQ(sim.step_count(), 2500);
  EXPECT_NEAR(sim.strain(), 0.05, 1e-12);
  ASSERT_EQ(sim.particles().size(), 30u);

  sim.run_steps(50);
  EXPECT_EQ(sim.step_count(), 2550);
  const auto& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 r = p.position[i];
    ASSERT_TRUE(std::isfinite(r.x + r.y + r.z)) << i;
  }
}

}  // namespace
}  // namespace densa
