// Writes checkpoint.bin (layout: io/checkpoint.hpp) field by field, in the order
// io/checkpoint_read.cpp reads it; the byte primitives are io/checkpoint_format.
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include "engine/errors.hpp"
#include "io/checkpoint.hpp"
#include "io/checkpoint_format.hpp"
#include "io/config.hpp"

namespace densa::io {

namespace {

// The clock, the neighbour-build bookkeeping and the box: the payload after the config.
void put_clock(CheckpointWriter& w, const engine::Simulation& sim) {
  w.put<double>(sim.time());
  w.put<std::int64_t>(sim.step_count());
  w.put<double>(sim.dt());
  w.put<double>(sim.time() - sim.time_since_build());
  w.put<std::int64_t>(sim.neighbor_builds());
  w.put<double>(sim.box().length());
}

// Every particle field in the store's order, the run-and-tumble clocks as two arrays (each
// run's index, the end of the run) before the runs' origins.
void put_particles(CheckpointWriter& w, const engine::ParticleStore& p) {
  w.put_vector(p.position);
  w.put_vector(p.velocity);
  w.put_vector(p.omega);
  w.put_vector(p.force);
  w.put_vector(p.torque);
  w.put_vector(p.displacement);
  w.put_vector(p.external_force);
  w.put_vector(p.radius);
  w.put_vector(p.mass);
  w.put_vector(p.inertia);
  w.put_vector(p.id);
  w.put_vector(p.type);
  w.put_vector(p.active);
  w.put_vector(p.image);
  w.put_vector(p.nonaffine_before_build);
  std::vector<std::int64_t> run_index(p.size());
  std::vector<double> run_end(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    run_index[i] = p.tumble[i].index;
    run_end[i] = p.tumble[i].run_end;
  }
  w.put_vector(run_index);
  w.put_vector(run_end);
  w.put_vector(p.run_origin);
}

// The pair list: both indices of each pair and its contact history.
void put_pairs(CheckpointWriter& w, const engine::PairList& pairs) {
  w.put_vector(pairs.first());
  w.put_vector(pairs.second());
  w.put_vector(pairs.history());
}

// A c(r)'s bins: sums, counts, sample count, mean square sum.
void put_correlation_bins(CheckpointWriter& w, engine::VelocityCorrelation c) {
  w.put_vector(c.sums());
  w.put_vector(c.counts());
  w.put<std::int32_t>(c.sample_count());
  w.put<double>(c.mean_square_sum());
}

// The run loop's bookkeeping (format 2: the c(r) samples of a window that can move and the
// earlier timings first), then the frame counters and the c(r) sum.
void put_run_state(CheckpointWriter& w, const RunState& state) {
  w.put<std::uint64_t>(state.correlation_samples.size());
  for (const CorrelationSample& s : state.correlation_samples) {
    w.put<double>(s.strain);
    put_correlation_bins(w, s.c);
  }
  const TimingTotals& t = state.timings;
  for (const std::int64_t v : {t.processes, t.steps, t.neighbor_builds}) w.put<std::int64_t>(v);
  for (const double v : {t.loop_seconds, t.kernels.neighbor, t.kernels.pair, t.kernels.reduce,
                         t.kernels.integrate, t.kernels.output, t.team_waits.after_opening,
                         t.team_waits.after_pairs, t.team_waits.at_end, t.team_waits.team_seconds})
    w.put<double>(v);
  w.put<std::int64_t>(state.vtk_frames);
  w.put<std::int64_t>(state.render_frames);
  w.put<double>(state.correlation.r_max());
  put_correlation_bins(w, state.correlation);
}

// The header over the placeholder at the file's start, once the payload's size and checksum
// are known.
void write_header(int fd, const std::string& tmp, const engine::Parameters& prm,
                  const CheckpointWriter& w) {
  std::string header(kCheckpointMagic, 8);
  auto append = [&](auto v) { header.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
  append(kCheckpointVersion);
  append(kCheckpointEndianMark);
  append(checkpoint_physics_hash(prm, kCheckpointVersion));
  append(w.size());
  append(w.checksum());
  if (::pwrite(fd, header.data(), header.size(), 0) != static_cast<ssize_t>(header.size()))
    throw InputError(fmt::format("write failed for '{}'", tmp));
}

// FILE.tmp becomes `file` (the file there before becomes `previous`, when given), and the
// renames reach the disk too: after a power cut the directory names the files that were
// written.
void install_checkpoint(const std::filesystem::path& tmp, const std::filesystem::path& file,
                        const std::filesystem::path& previous) {
  std::error_code ec;
  if (!previous.empty() && std::filesystem::exists(file, ec))
    std::filesystem::rename(file, previous);
  std::filesystem::rename(tmp, file);
  const std::filesystem::path dir = file.has_parent_path() ? file.parent_path() : ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace

void write_checkpoint(const std::filesystem::path& file, const engine::Simulation& sim,
                      const RunState& state, const std::filesystem::path& previous) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw InputError(fmt::format("cannot write checkpoint '{}'", tmp.string()));
  try {
    CheckpointWriter w(fd, tmp.string());
    // The header's size and checksum are known at the end: a placeholder first.
    const std::string placeholder(kCheckpointHeaderBytes, '\0');
    w.write_all(placeholder.data(), placeholder.size());
    w.put_string(config_to_toml(sim.params()));
    put_clock(w, sim);
    put_particles(w, sim.particles());
    put_pairs(w, sim.pairs());
    put_run_state(w, state);
    w.flush();
    write_header(fd, tmp.string(), sim.params(), w);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::fsync(fd);
  ::close(fd);
  install_checkpoint(tmp, file, previous);
}

}  // namespace densa::io
