// What checkpoint format 2 adds (io/checkpoint.hpp): the image counts, the non-affine
// displacements and the run-and-tumble clocks. A file whose checksum matches but whose numbers
// the engine cannot go on from is refused naming the particle: a count that is not a whole
// number, a non-finite displacement, a Poisson clock far behind its time or missing (its next
// step would add up runs for ever).
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/simulation.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "tests/support/scratch_dir.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;
constexpr std::size_t kHeader = 40;

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class CheckpointFormat2 : public testing::Test {
 protected:
  void SetUp() override {
    engine::Parameters p;
    p.system.n = 30;
    p.system.phi = 0.3;
    p.shear.rate = 0.05;
    p.active.fraction = 0.5;
    p.active.force = 1.0;
    p.active.persistence = 0.05;
    p.active.clock = "poisson";
    engine::Simulation sim(p);
    sim.run_steps(200);
    n_ = sim.particles().size();
    for (std::size_t i = 0; i < n_; ++i)
      if (sim.particles().active[i]) active_ = i;
    io::RunState state;
    state.correlation = engine::VelocityCorrelation(1.0, 8);
    io::write_checkpoint(dir_.path / "good.bin", sim, state);
    good_ = slurp(dir_.path / "good.bin");
  }
  // Where format 2's arrays begin: after the config, six scalars and the format-1 particle
  // arrays (seven of Vec3, four of 8 bytes, type and the activity flags), each with its length.
  std::size_t image_at() const {
    std::uint64_t len = 0;
    std::memcpy(&len, good_.data() + kHeader, 8);
    return kHeader + 8 + len + 6 * 8 + 7 * (8 + 24 * n_) + 4 * (8 + 8 * n_) + (8 + 4 * n_) +
           (8 + n_);
  }
  std::size_t nonaffine_at() const { return image_at() + 8 + 24 * n_; }
  std::size_t run_index_at() const { return nonaffine_at() + 8 + 24 * n_; }
  std::size_t run_end_at() const { return run_index_at() + 8 + 8 * n_; }
  template <class T>
  void expect_refused(std::size_t at, T bad, const std::string& what) {
    std::string file = good_;
    std::memcpy(file.data() + at, &bad, sizeof(T));
    const std::uint64_t sum =
        io::fnv1a_update(io::kFnv1aOffset, file.data() + kHeader, file.size() - kHeader);
    std::memcpy(file.data() + 32, &sum, 8);
    std::ofstream(dir_.path / "bad.bin", std::ios::binary) << file;
    try {
      io::read_checkpoint(dir_.path / "bad.bin");
      ADD_FAILURE() << "accepted: " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
  testing_support::ScratchDir dir_{"densa_ckpt2_"};
  std::string good_;
  std::size_t n_ = 0, active_ = 0;
};

TEST_F(CheckpointFormat2, TheGoodFileLoads) {
  std::int64_t length = 0;
  std::memcpy(&length, good_.data() + image_at(), 8);
  ASSERT_EQ(static_cast<std::size_t>(length), n_);  // the offsets are right
  std::memcpy(&length, good_.data() + run_end_at(), 8);
  ASSERT_EQ(static_cast<std::size_t>(length), n_);
  EXPECT_NO_THROW(io::read_checkpoint(dir_.path / "good.bin"));
}

TEST_F(CheckpointFormat2, NumbersTheEngineCannotGoOnFromAreRefused) {
  // Particle 3's image count y, then z: not whole, then beyond 2^52.
  expect_refused(image_at() + 8 + 3 * 24 + 8, 0.5, "particle 3 has an image count out of range");
  expect_refused(image_at() + 8 + 3 * 24 + 16, 0x1p60, "particle 3 has an image count");
  expect_refused(nonaffine_at() + 8 + 5 * 24, std::numeric_limits<double>::quiet_NaN(),
                 "particle 5 has a non-finite displacement");
  // The active particle's Poisson clock: far behind its time, or none.
  expect_refused(run_end_at() + 8 + active_ * 8, -1e15, "run-and-tumble clock out of range");
  expect_refused(run_index_at() + 8 + active_ * 8, engine::TumbleClock::kNoRun,
                 "has no run-and-tumble clock");
}

// The checkpoint fuzzer's format-2 seed (docs/reliability.md): a flag byte, then a good file.
TEST(CheckpointFormat2Seed, TheFuzzersSeedLoadsAndSteps) {
  testing_support::ScratchDir dir("densa_ckpt2_seed_");
  const std::string seed =
      slurp(fs::path(DENSA_SOURCE_DIR) / "fuzz/corpus/checkpoint/active_poisson_n30_format2.bin");
  ASSERT_GT(seed.size(), kHeader + 1);
  std::ofstream(dir.path / "seed.bin", std::ios::binary) << seed.substr(1);
  auto loaded = io::read_checkpoint(dir.path / "seed.bin");
  EXPECT_EQ(loaded.params.active.clock, "poisson");
  EXPECT_TRUE(loaded.params.active.zero_net_force);
  EXPECT_NO_THROW(loaded.sim->step());
}

}  // namespace
}  // namespace densa
