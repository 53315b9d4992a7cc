// Checkpoint and restart (issue: "checkpoints that never lose a run"): bitwise continuation,
// refusal of damaged files, survival of a kill in the middle of a write.
#include <gtest/gtest.h>
#include <omp.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "engine/errors.hpp"
#include "io/checkpoint.hpp"
#include "tests/support/file_bytes.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;

engine::Parameters active_params() {
  engine::Parameters p;
  p.system.n = 250;
  p.system.phi = 0.55;
  p.active.fraction = 0.3;
  p.active.force = 1.0;
  p.active.persistence = 0.5;
  p.run.skin = 0.05;  // rebuild often so that the restart crosses rebuilds
  return p;
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("densa_ckpt_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool same(const std::vector<engine::Vec3>& a, const std::vector<engine::Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
}

TEST(Checkpoint, RunOf2nStepsEqualsNPlusCheckpointPlusResumePlusN) {
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    const int n = 700;
    engine::Simulation straight(active_params());
    straight.run_steps(2 * n);

    engine::Simulation first(active_params());
    first.run_steps(n);
    const auto file = scratch("exact") / "checkpoint.bin";
    io::RunState state;
    state.correlation = engine::VelocityCorrelation(5.0, 10);
    io::write_checkpoint(file, first, state);
    auto loaded = io::read_checkpoint(file);
    loaded.sim->run_steps(n);
    const auto& a = straight.particles();
    const auto& b = loaded.sim->particles();
    EXPECT_TRUE(same(a.position, b.position)) << threads << " threads";
    EXPECT_TRUE(same(a.velocity, b.velocity));
    EXPECT_TRUE(same(a.omega, b.omega));
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(straight.step_count(), loaded.sim->step_count());
    EXPECT_GT(straight.neighbor_builds(), 2);
  }
}

// Checkpoints are streamed in 1 MiB chunks (io/checkpoint_format.hpp): a checkpoint of several
// chunks round-trips every field; a flipped byte in a later chunk and a missing last byte are
// refused.
TEST(Checkpoint, ACheckpointOfSeveralChunksRoundTripsAndIsChecked) {
  engine::Parameters p = active_params();
  p.system.n = 12000;
  p.system.phi = 0.5;
  engine::Simulation sim(p);
  sim.run_steps(3);
  const auto dir = scratch("chunks");
  const auto file = dir / "checkpoint.bin";
  io::RunState state;
  state.correlation = engine::VelocityCorrelation(5.0, 10);
  io::write_checkpoint(file, sim, state);
  const auto bytes = fs::file_size(file);
  ASSERT_GT(bytes, std::uintmax_t{3} << 20);  // more than three chunks
  auto loaded = io::read_checkpoint(file);
  const auto& a = sim.particles();
  const auto& b = loaded.sim->particles();
  EXPECT_TRUE(same(a.position, b.position));
  EXPECT_TRUE(same(a.velocity, b.velocity));
  EXPECT_TRUE(same(a.omega, b.omega));
  EXPECT_TRUE(same(a.force, b.force));
  EXPECT_TRUE(same(a.displacement, b.displacement));
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(sim.pairs().first(), loaded.sim->pairs().first());
  EXPECT_EQ(sim.pairs().second(), loaded.sim->pairs().second());
  EXPECT_TRUE(same(sim.pairs().history(), loaded.sim->pairs().history()));
  EXPECT_TRUE(same(a.torque, b.torque));
  EXPECT_EQ(a.radius, b.radius);
  EXPECT_EQ(a.active, b.active);
  EXPECT_EQ(sim.step_count(), loaded.sim->step_count());
  std::ifstream in(file, std::ios::binary);
  const std::string s1((std::istreambuf_iterator<char>(in)), {});

  std::string flipped = s1;
  flipped[(std::size_t{5} << 19) + 17] ^= 0x10;  // in the third chunk
  std::ofstream(dir / "flipped.bin", std::ios::binary) << flipped;
  EXPECT_THROW(io::read_checkpoint(dir / "flipped.bin"), InputError);
  std::ofstream(dir / "short.bin", std::ios::binary) << s1.substr(0, s1.size() - 1);
  EXPECT_THROW(io::read_checkpoint(dir / "short.bin"), InputError);
}

TEST(Checkpoint, DamagedOrForeignFilesAreRefused) {
  engine::Parameters p = active_params();
  p.system.n = 120;
  engine::Simulation sim(p);
  const auto dir = scratch("damaged");
  const auto good = dir / "checkpoint.bin";
  io::write_checkpoint(good, sim, io::RunState{0, 0, engine::VelocityCorrelation(5.0, 4), {}, {}});
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto write = [&](const std::string& name, const std::string& content) {
    const auto f = dir / name;
    std::ofstream(f, std::ios::binary) << content;
    return f;
  };
  auto message = [&](const fs::path& f) {
    try {
      io::read_checkpoint(f);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(write("truncated.bin", bytes.substr(0, bytes.size() / 2))).find("truncated"),
            std::string::npos);
  std::string flipped = bytes;
  flipped[bytes.size() - 100] ^= 0x5a;
  EXPECT_NE(message(write("flipped.bin", flipped)).find("corrupted"), std::string::npos);
  std::string version = bytes;
  version[8] = 99;
  EXPECT_NE(message(write("version.bin", version)).find("version"), std::string::npos);
  EXPECT_NE(message(write("magic.bin", "hello world, not a checkpoint at all......")).find("magic"),
            std::string::npos);
  EXPECT_NE(message(dir / "missing.bin").find("cannot read"), std::string::npos);
  EXPECT_NO_THROW(io::read_checkpoint(good));
}

// A kill in the middle of a write, at chosen bytes: a child process may write at most `limit`
// bytes to a file (RLIMIT_FSIZE); its write past them raises SIGXFSZ, whose handler kills the
// process with SIGKILL right there, between two write() calls of the checkpoint.
extern "C" void kill_self(int) { ::kill(::getpid(), SIGKILL); }

// Writes a checkpoint of `sim` to `file` in a child killed after `limit` bytes; its exit status.
int write_killed_after(std::uintmax_t limit, const fs::path& file, const engine::Simulation& sim,
                       const io::RunState& state) {
  const pid_t child = fork();
  if (child == 0) {
    const rlimit most{static_cast<rlim_t>(limit), static_cast<rlim_t>(limit)};
    ::signal(SIGXFSZ, kill_self);
    if (::setrlimit(RLIMIT_FSIZE, &most) != 0) ::_exit(10);
    try {
      io::write_checkpoint(file, sim, state);
    } catch (...) {
      ::_exit(11);
    }
    ::_exit(12);  // the whole checkpoint fitted
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return status;
}

// The kill leaves the write's temporary file cut at that byte, and the last checkpoint as it
// was, byte for byte: still the one that loads. Killed before the first byte, in the header,
// after a page, halfway, in the last word and before the last byte.
// ThreadSanitizer defers a signal's handler to its own safe points: the write past the limit
// then fails with EFBIG and throws before the SIGKILL arrives, which is not the kill this test
// makes. It runs in the plain and the ASan builds.
#if defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define DENSA_DEFERRED_SIGNALS 1
#endif
#endif
#if defined(__SANITIZE_THREAD__)
#define DENSA_DEFERRED_SIGNALS 1
#endif
TEST(Checkpoint, KillDuringWriteLeavesTheLastCheckpoint) {
#ifdef DENSA_DEFERRED_SIGNALS
  GTEST_SKIP() << "ThreadSanitizer defers signal handlers";
#endif
  engine::Parameters p = active_params();
  p.system.n = 2000;
  p.system.phi = 0.4;
  engine::Simulation sim(p);
  const auto dir = scratch("kill");
  const auto file = dir / "checkpoint.bin";
  const fs::path tmp = file.string() + ".tmp";
  io::RunState state{0, 0, engine::VelocityCorrelation(5.0, 4), {}, {}};
  io::write_checkpoint(file, sim, state);
  const std::string last = testing_support::slurp(file);
  sim.run_steps(5);  // the next checkpoint differs
  io::write_checkpoint(dir / "next.bin", sim, state);
  const std::uintmax_t next = fs::file_size(dir / "next.bin");
  for (const std::uintmax_t limit : {std::uintmax_t{0}, std::uintmax_t{20}, std::uintmax_t{4096},
                                     next / 2, next - 8, next - 1}) {
    SCOPED_TRACE(::testing::Message() << "killed after " << limit << " of " << next << " bytes");
    const int status = write_killed_after(limit, file, sim, state);
    // Killed: a write went past the limit.
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;
    EXPECT_TRUE(testing_support::slurp(file) == last) << "the last checkpoint was changed";
    EXPECT_EQ(io::read_checkpoint(file).sim->step_count(), 0);
    // The write was going to the temporary file, which the kill cut at the limit.
    ASSERT_TRUE(fs::exists(tmp));
    EXPECT_EQ(fs::file_size(tmp), limit);
    EXPECT_THROW(io::read_checkpoint(tmp), InputError);
  }
  // Given room, the child writes the whole of the next one, which then loads.
  EXPECT_EQ(WEXITSTATUS(write_killed_after(std::uintmax_t{1} << 40, file, sim, state)), 12);
  EXPECT_FALSE(fs::exists(tmp));
  EXPECT_EQ(io::read_checkpoint(file).sim->step_count(), 5);
}

}  // namespace
}  // namespace densa
