// Every config and checkpoint input the fuzzers (fuzz/, docs/reliability.md) found to crash,
// hit undefined behaviour or let the wrong exception escape, reduced to what it shows (the .vtu
// finds: vtu_fuzz_regression_test.cpp). The raw inputs also stay in the seed corpora
// (fuzz/corpus/<target>/crash-*), which CI replays on every run.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>

#include "engine/errors.hpp"
#include "engine/simulation.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "tests/support/file_bytes.hpp"
#include "tests/support/scratch_dir.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;

// --- config (fuzz/config_fuzzer.cpp) -----------------------------------------------------------

// config crash-e9f16f04: `--set output.dir=<bytes 0xFF...>` was accepted as a bare word; the
// first config_to_toml (config.toml, every checkpoint) then threw nlohmann's type_error 316
// instead of an InputError, and a checkpoint could never have been written.
TEST(FuzzRegression, BareWordOverrideThatIsNotUtf8IsAnInputError) {
  EXPECT_THROW(io::parse_config("", "t", {"output.dir=\xff\xff\xff"}), InputError);
  EXPECT_THROW(io::parse_config("", "t", {"output.dir=runs/\xc3"}), InputError);
  EXPECT_THROW(io::parse_config("", "t", {"output.dir=\xc0\x80"}), InputError);      // overlong
  EXPECT_THROW(io::parse_config("", "t", {"output.dir=\xed\xa0\x80"}), InputError);  // surrogate
  // Valid UTF-8 bare words are still strings.
  EXPECT_EQ(io::parse_config("", "t", {"output.dir=runs/\xc3\xa9t\xc3\xa9 1"}).output.dir,
            "runs/\xc3\xa9t\xc3\xa9 1");
}

// Found with the one above: config_to_toml quoted strings the JSON way, which leaves DEL (and
// other characters TOML requires escaped) raw, so such an output.dir made every checkpoint's
// embedded config unreadable on resume.
TEST(FuzzRegression, StringsWithControlCharactersRoundTripThroughConfigToToml) {
  const auto p =
      io::parse_config("[output]\ndir = \"a\\u007Fb\\u0001c\\td\\\"e\\\\f\\ng\"\n", "t", {});
  const auto q = io::parse_config(io::config_to_toml(p), "round trip", {});
  EXPECT_EQ(q.output.dir, p.output.dir);
  EXPECT_EQ(io::physics_hash(q), io::physics_hash(p));
}

// Found by trying the checkpoint checks on `densa run --set ...`: active.force = 1e300 ran into
// UB in the cell list (float-cast-overflow in CellList::coord), and contact.kn = 1e300 or a
// strain of 1e300 overflowed the step count, so the run "completed" without a step.
TEST(FuzzRegression, AbsurdForcesRatesAndRunLengthsAreInputErrors) {
  engine::Parameters p;
  p.active.fraction = 0.3;
  p.active.force = 1.0;
  EXPECT_NO_THROW(engine::Simulation::validate(p));
  for (const char* set :
       {"active.force=1e300", "contact.kn=1e300", "shear.rate=1e200", "shear.strain=1e300"}) {
    engine::Parameters q = io::parse_config("", "t", {"active.fraction=0.3", set});
    EXPECT_THROW(engine::Simulation::validate(q), InputError) << set;
  }
}

// The checkpoint fuzzer's find crash-404fd29a (a clock 1.25e19 persistence times from the
// activity's start: UB in the tumble index's float-to-int64 cast) can be asked for by a config
// too: a persistence time so short that the run spans more than 2^52 of them.
TEST(FuzzRegression, APersistenceTooShortForTheRunIsAnInputError) {
  engine::Parameters q =
      io::parse_config("", "t", {"active.fraction=0.3", "active.persistence=1e-20"});
  try {
    engine::Simulation::validate(q);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("active.persistence"), std::string::npos) << e.what();
  }
  q.active.fraction = 0.0;  // no active particles: no tumbles to count
  EXPECT_NO_THROW(engine::Simulation::validate(q));
  q = io::parse_config("", "t", {"active.fraction=0.3", "active.persistence=1e-9"});
  EXPECT_NO_THROW(engine::Simulation::validate(q));  // the default run: ~1e10 persistence times
}

// --- checkpoint (fuzz/checkpoint_fuzzer.cpp) ---------------------------------------------------

using testing_support::slurp;

void spit(const fs::path& f, const std::string& bytes) {
  std::ofstream out(f, std::ios::binary | std::ios::trunc);
  out << bytes;
}

// The header layout of io/checkpoint.hpp: magic, version, endianness, physics hash, payload
// size, FNV-1a of the payload, then the payload (config text first).
constexpr std::size_t kHeader = 40;

void reseal(std::string& file) {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::size_t k = kHeader; k < file.size(); ++k) {
    h ^= static_cast<unsigned char>(file[k]);
    h *= 1099511628211ULL;
  }
  std::memcpy(file.data() + 32, &h, 8);
}

// Byte offset of position[i] in a checkpoint file (config string, 6 scalars, vector size).
std::size_t position_offset(const std::string& file, std::size_t i) {
  std::uint64_t len = 0;
  std::memcpy(&len, file.data() + kHeader, 8);
  return kHeader + 8 + len + 6 * 8 + 8 + i * sizeof(engine::Vec3);
}

class CheckpointFuzzRegression : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = std::make_unique<testing_support::ScratchDir>("densa_fuzz_regression_");
    dir_ = scratch_->path;
    engine::Parameters p;
    p.system.n = 30;
    p.system.phi = 0.4;
    p.active.fraction = 0.3;
    p.active.force = 1.0;
    engine::Simulation sim(p);
    sim.run_steps(20);
    io::RunState state;
    state.correlation = engine::VelocityCorrelation(0.5 * sim.box().length(), 8);
    io::write_checkpoint(dir_ / "good.bin", sim, state);
    good_ = slurp(dir_ / "good.bin");
  }

  // read_checkpoint of `bytes` (resealed): must throw InputError mentioning `what`.
  void expect_refused(std::string bytes, const std::string& what) {
    reseal(bytes);
    spit(dir_ / "bad.bin", bytes);
    try {
      io::read_checkpoint(dir_ / "bad.bin");
      ADD_FAILURE() << "accepted a checkpoint with " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }

  std::unique_ptr<testing_support::ScratchDir> scratch_;
  fs::path dir_;
  std::string good_;
};

TEST_F(CheckpointFuzzRegression, TheUnmodifiedCheckpointLoadsAndSteps) {
  auto ck = io::read_checkpoint(dir_ / "good.bin");
  ck.sim->step();
  EXPECT_EQ(ck.sim->step_count(), 21);
}

// checkpoint crash-1a9dfac9: position[7].y = 5.7e154 with a valid checksum. The first step's
// minimum image converted y/L to int (UBSan: float-cast-overflow in LeesEdwardsBox::
// minimum_image); a NaN or out-of-box position also indexed past the cell list.
TEST_F(CheckpointFuzzRegression, PositionOutsideTheBoxIsRefused) {
  for (double bad : {5.672950723073273e+154, -1e-3, 1e3, std::nan("")}) {
    std::string file = good_;
    std::memcpy(file.data() + position_offset(file, 7) + 8, &bad, 8);
    expect_refused(file, "outside the box");
  }
}

// Byte offset of mass[i]: after seven Vec3 arrays (position to external_force) and radius.
std::size_t mass_offset(const std::string& file, std::size_t n, std::size_t i) {
  return position_offset(file, 0) + 7 * (n * sizeof(engine::Vec3) + 8) + (n * 8 + 8) + i * 8;
}

// The fuzzer's input format (fuzz/checkpoint_fuzzer.cpp): a flag byte, then the file, whose
// header the harness repairs when bit 0 is set (payload size, checksum, physics hash).
std::string as_the_fuzzer_ran_it(const std::string& input) {
  std::string file = input.substr(1);
  if (!(input[0] & 1) || file.size() < kHeader + 8) return file;
  const std::uint64_t size = file.size() - kHeader;
  std::memcpy(file.data() + 24, &size, 8);
  reseal(file);
  std::uint64_t len = 0;
  std::memcpy(&len, file.data() + kHeader, 8);
  if (len <= size - 8) {
    try {
      const auto p = io::parse_config(file.substr(kHeader + 8, len), "embedded", {});
      std::uint32_t version = 0;
      std::memcpy(&version, file.data() + 8, 4);
      const std::uint64_t hash = io::checkpoint_physics_hash(p, version);
      std::memcpy(file.data() + 16, &hash, 8);
    } catch (const InputError&) {
    }
  }
  return file;
}

// checkpoint crash-5aa34a94: a finite, positive mass that the particle's radius and the
// config's density do not give. The first step's half kick dt/2m F made its velocity NaN
// (an infinite dt/2m times a zero force component), and the minimum image of the rebuild
// converted the NaN to int (UBSan: float-cast-overflow in LeesEdwardsBox::minimum_image).
// The loader now checks mass and inertia against the radius; the step stops at a position
// that is not a number (HealthCheck.NonFiniteMotionAfterTheDriftNamesTheParticle).
TEST_F(CheckpointFuzzRegression, MassOrInertiaThatTheRadiusDoesNotGiveIsRefused) {
  const std::size_t n = 30;
  for (double bad : {1e-310, 1e-300, 2.0, 1e300}) {
    std::string file = good_;
    std::memcpy(file.data() + mass_offset(file, n, 7), &bad, 8);
    expect_refused(file, "particle 7 has a mass or inertia its radius and system.density");
  }
  // The inertia follows the mass array.
  std::string file = good_;
  const double bad = 1e-310;
  std::memcpy(file.data() + mass_offset(file, n, n) + 8 + 3 * 8, &bad, 8);
  expect_refused(file, "particle 3 has a mass or inertia");
  // The fuzzer's own input.
  spit(dir_ / "crash.bin",
       as_the_fuzzer_ran_it(
           slurp(fs::path(DENSA_SOURCE_DIR) /
                 "fuzz/corpus/checkpoint/crash-5aa34a94-mass-its-radius-does-not-give")));
  try {
    io::read_checkpoint(dir_ / "crash.bin");
    ADD_FAILURE() << "accepted the fuzzer's checkpoint";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has a mass or inertia"), std::string::npos) << e.what();
  }
}

// checkpoint crash-5c2d3bfa (a CI fuzz run): a neighbour build count of 2^63 - 1, which makes
// the first rebuild's ++builds overflow (UBSan: signed-integer-overflow in PairList::build). The
// loader refuses counts the run would overflow: the step and build counts, and the frame
// counters the run loop increments.
TEST_F(CheckpointFuzzRegression, CountersTheRunWouldOverflowAreRefused) {
  std::uint64_t len = 0;
  std::memcpy(&len, good_.data() + kHeader, 8);
  const std::size_t builds_at = kHeader + 8 + len + 4 * 8;  // after time, step, dt, build_time
  std::int64_t builds = 0;
  std::memcpy(&builds, good_.data() + builds_at, 8);
  ASSERT_GE(builds, 1);  // the offset is right: the good file's count
  ASSERT_LE(builds, 21);
  for (std::int64_t bad :
       {std::numeric_limits<std::int64_t>::max(), std::int64_t{-1}, (std::int64_t{1} << 62) + 1}) {
    std::string file = good_;
    std::memcpy(file.data() + builds_at, &bad, 8);
    expect_refused(file, "neighbour build count out of range");
  }
  // The step count, the second scalar.
  {
    std::string file = good_;
    const std::int64_t bad = std::numeric_limits<std::int64_t>::max();
    std::memcpy(file.data() + kHeader + 8 + len + 8, &bad, 8);
    expect_refused(file, "step count out of range");
  }
  // The frame counters lie before the velocity correlation's 8 bins: from the end, its mean
  // square (8), sample count (4), counts and sums (8 + 64 each) and r_max (8).
  const std::size_t render_frames_at = good_.size() - (8 + 4 + 2 * (8 + 64) + 8) - 8;
  for (std::size_t at : {render_frames_at, render_frames_at - 8}) {
    std::int64_t frames = -1;
    std::memcpy(&frames, good_.data() + at, 8);
    ASSERT_EQ(frames, 0);
    std::string file = good_;
    const std::int64_t bad = std::numeric_limits<std::int64_t>::max();
    std::memcpy(file.data() + at, &bad, 8);
    expect_refused(file, "frame counters out of range");
  }
  // The fuzzer's own input.
  spit(dir_ / "crash.bin",
       as_the_fuzzer_ran_it(slurp(fs::path(DENSA_SOURCE_DIR) /
                                  "fuzz/corpus/checkpoint/crash-5c2d3bfa-build-count-overflow")));
  try {
    io::read_checkpoint(dir_ / "crash.bin");
    ADD_FAILURE() << "accepted the fuzzer's checkpoint";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("neighbour build count out of range"), std::string::npos)
        << e.what();
  }
}

// checkpoint timeout (a CI fuzz run): a Poisson run-and-tumble clock checked at the file's time,
// with a step count whose next step, t = (step + 1) dt, lies far later. The first step added up
// every run in between, one logarithm each (up to 2^52 of them): more than the fuzzer's 10 s.
// The loader refuses a time that is not step x dt.
TEST_F(CheckpointFuzzRegression, ATimeThatIsNotTheStepCountTimesTheTimeStepIsRefused) {
  engine::Parameters p;
  p.system.n = 30;
  p.system.phi = 0.4;
  p.active.fraction = 0.3;
  p.active.force = 1.0;
  p.active.clock = "poisson";
  engine::Simulation sim(p);
  sim.run_steps(20);
  io::RunState state;
  state.correlation = engine::VelocityCorrelation(0.5 * sim.box().length(), 8);
  io::write_checkpoint(dir_ / "poisson.bin", sim, state);
  const std::string good = slurp(dir_ / "poisson.bin");
  EXPECT_NO_THROW(io::read_checkpoint(dir_ / "poisson.bin").sim->step());

  std::uint64_t len = 0;
  std::memcpy(&len, good.data() + kHeader, 8);
  const std::size_t time_at = kHeader + 8 + len, step_at = time_at + 8;
  std::int64_t step = 0;
  double time = 0.0;
  std::memcpy(&step, good.data() + step_at, 8);
  std::memcpy(&time, good.data() + time_at, 8);
  ASSERT_EQ(step, 20);  // the offsets are right
  ASSERT_EQ(time, 20 * sim.dt());
  for (std::int64_t bad : {std::int64_t{21}, std::int64_t{19}, std::int64_t{1} << 40}) {
    std::string file = good;
    std::memcpy(file.data() + step_at, &bad, 8);
    expect_refused(file, "time is not step count x time step");
  }
  std::string file = good;
  const double later = std::nextafter(time, 1.0);
  std::memcpy(file.data() + time_at, &later, 8);
  expect_refused(file, "time is not step count x time step");
}

}  // namespace
}  // namespace densa
