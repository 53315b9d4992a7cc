// The checkpoint's format 2 (io/checkpoint.hpp): the c(r) samples of a moving window and the
// earlier processes' timings come back as written; format 1 files still read; and a run's
// newest checkpoint moves to checkpoint.prev.bin only once the new one is complete.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/errors.hpp"
#include "io/checkpoint.hpp"
#include "tests/support/file_bytes.hpp"
#include "tests/support/scratch_dir.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;

engine::Parameters small_params() {
  engine::Parameters p;
  p.system.n = 40;
  p.system.phi = 0.4;
  return p;
}

TEST(CheckpointFormat, CorrelationSamplesAndTimingsComeBackAsWritten) {
  testing_support::ScratchDir scratch("densa_ckpt_format_");
  engine::Simulation sim(small_params());
  sim.run_steps(5);
  io::RunState state;
  state.correlation = engine::VelocityCorrelation(0.5 * sim.box().length(), 6);
  for (int k = 0; k < 3; ++k) {
    sim.run_steps(3);
    engine::VelocityCorrelation one(state.correlation.r_max(), state.correlation.bins());
    one.add_sample(sim.particles().position, sim.particles().velocity, sim.box());
    state.correlation.add(one);
    state.correlation_samples.push_back({sim.strain(), one});
  }
  state.timings.processes = 2;
  state.timings.steps = 1234;
  state.timings.neighbor_builds = 7;
  state.timings.loop_seconds = 12.5;
  state.timings.kernels.pair = 3.25;
  state.timings.kernels.output = 0.5;
  state.timings.team_waits.after_pairs = 0.125;
  state.timings.team_waits.team_seconds = 25.0;
  io::write_checkpoint(scratch.path / "c.bin", sim, state);

  const io::LoadedCheckpoint back = io::read_checkpoint(scratch.path / "c.bin");
  ASSERT_EQ(back.state.correlation_samples.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    auto a = state.correlation_samples[k].c;
    auto b = back.state.correlation_samples[k].c;
    EXPECT_EQ(back.state.correlation_samples[k].strain, state.correlation_samples[k].strain);
    EXPECT_EQ(b.sums(), a.sums());
    EXPECT_EQ(b.counts(), a.counts());
    EXPECT_EQ(b.samples(), 1);
    EXPECT_EQ(b.r_max(), a.r_max());
    EXPECT_EQ(b.mean_square(), a.mean_square());
  }
  EXPECT_EQ(back.state.correlation.samples(), 3);
  const io::TimingTotals& t = back.state.timings;
  EXPECT_EQ(t.processes, 2);
  EXPECT_EQ(t.steps, 1234);
  EXPECT_EQ(t.neighbor_builds, 7);
  EXPECT_EQ(t.loop_seconds, 12.5);
  EXPECT_EQ(t.kernels.pair, 3.25);
  EXPECT_EQ(t.kernels.output, 0.5);
  EXPECT_EQ(t.team_waits.after_pairs, 0.125);
  EXPECT_EQ(t.team_waits.team_seconds, 25.0);
}

// fuzz/corpus/checkpoint/active_n30.bin is a format 1 file (after the fuzzer's flag byte).
TEST(CheckpointFormat, AFormatOneFileReadsWithNoSamplesAndNoTimings) {
  testing_support::ScratchDir scratch("densa_ckpt_format_");
  const std::string seed =
      testing_support::slurp(fs::path(DENSA_SOURCE_DIR) / "fuzz/corpus/checkpoint/active_n30.bin");
  ASSERT_GT(seed.size(), 13u);
  ASSERT_EQ(seed[9], 1);  // the version's low byte
  std::ofstream(scratch.path / "v1.bin", std::ios::binary) << seed.substr(1);
  const io::LoadedCheckpoint ck = io::read_checkpoint(scratch.path / "v1.bin");
  EXPECT_TRUE(ck.state.correlation_samples.empty());
  EXPECT_EQ(ck.state.timings.processes, 0);
  EXPECT_EQ(ck.state.timings.steps, 0);
  EXPECT_EQ(ck.sim->params().system.n, 30);
}

TEST(CheckpointFormat, TheNewestBecomesThePreviousOnlyOnceTheNewOneIsComplete) {
  testing_support::ScratchDir scratch("densa_ckpt_format_");
  const fs::path file = io::checkpoint_file(scratch.path);
  const fs::path prev = io::previous_checkpoint_file(scratch.path);
  engine::Simulation sim(small_params());
  io::RunState state;
  state.correlation = engine::VelocityCorrelation(0.5 * sim.box().length(), 4);
  sim.run_steps(2);
  io::write_checkpoint(file, sim, state, prev);
  EXPECT_FALSE(fs::exists(prev));  // nothing before the first
  sim.run_steps(2);
  io::write_checkpoint(file, sim, state, prev);
  EXPECT_EQ(io::read_checkpoint(prev).sim->step_count(), 2);
  EXPECT_EQ(io::read_checkpoint(file).sim->step_count(), 4);
  // A write that fails (here: FILE.tmp cannot be created) leaves both as they were.
  fs::create_directories(file.string() + ".tmp");
  sim.run_steps(2);
  EXPECT_THROW(io::write_checkpoint(file, sim, state, prev), InputError);
  EXPECT_EQ(io::read_checkpoint(prev).sim->step_count(), 2);
  EXPECT_EQ(io::read_checkpoint(file).sim->step_count(), 4);
}

}  // namespace
}  // namespace densa
