// Reads checkpoint.bin (layout: io/checkpoint.hpp) field by field, in the order
// io/checkpoint_write.cpp writes it; the byte primitives are io/checkpoint_format, the checks
// of a restored state io/checkpoint_validation.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "engine/errors.hpp"
#include "io/checkpoint.hpp"
#include "io/checkpoint_format.hpp"
#include "io/checkpoint_validation.hpp"
#include "io/config.hpp"

namespace densa::io {

namespace {

struct CheckpointHeader {
  std::uint32_t version = 0;
  std::uint64_t hash = 0;  // physics hash of the embedded config
  std::uint64_t size = 0;  // payload bytes
  std::uint64_t sum = 0;   // FNV-1a of the payload
};

// The header, checked against the file: its magic, its endianness, a format version this densa
// reads and the payload's size.
CheckpointHeader read_header(std::istream& in, const std::filesystem::path& file) {
  std::error_code ec;
  const std::uintmax_t file_bytes = std::filesystem::file_size(file, ec);
  if (ec) throw InputError(fmt::format("cannot read checkpoint '{}'", file.string()));
  char head[kCheckpointHeaderBytes];
  if (file_bytes < kCheckpointHeaderBytes || !in.read(head, kCheckpointHeaderBytes))
    throw InputError(
        fmt::format("checkpoint '{}' is truncated ({} bytes)", file.string(), file_bytes));
  if (std::memcmp(head, kCheckpointMagic, 8) != 0)
    throw InputError(fmt::format("'{}' is not a densa checkpoint (bad magic)", file.string()));
  CheckpointHeader h;
  std::uint32_t endian;
  std::memcpy(&h.version, head + 8, 4);
  std::memcpy(&endian, head + 12, 4);
  std::memcpy(&h.hash, head + 16, 8);
  std::memcpy(&h.size, head + 24, 8);
  std::memcpy(&h.sum, head + 32, 8);
  if (endian != kCheckpointEndianMark)
    throw InputError(
        fmt::format("checkpoint '{}' was written on a machine of other endianness", file.string()));
  if (h.version < kOldestCheckpointVersion || h.version > kCheckpointVersion)
    throw InputError(
        fmt::format("checkpoint '{}' has format version {}, this densa reads versions {} to {}",
                    file.string(), h.version, kOldestCheckpointVersion, kCheckpointVersion));
  if (file_bytes - kCheckpointHeaderBytes != h.size)
    throw InputError(fmt::format("checkpoint '{}' is truncated: {} payload bytes, header says {}",
                                 file.string(), file_bytes - kCheckpointHeaderBytes, h.size));
  return h;
}

// The first pass over the payload: its checksum, chunk by chunk; then back to the payload's
// start for the second pass, the parse.
void verify_checksum(std::istream& in, const std::filesystem::path& file,
                     const CheckpointHeader& header) {
  std::vector<char> chunk(
      static_cast<std::size_t>(std::min<std::uint64_t>(header.size, kCheckpointChunkBytes)));
  std::uint64_t h = kFnv1aOffset, left = header.size;
  while (left > 0) {
    const auto take =
        static_cast<std::size_t>(std::min<std::uint64_t>(left, kCheckpointChunkBytes));
    if (!in.read(chunk.data(), static_cast<std::streamsize>(take)))
      throw InputError(fmt::format("checkpoint '{}' is truncated", file.string()));
    h = fnv1a_update(h, chunk.data(), take);
    left -= take;
  }
  if (h != header.sum)
    throw InputError(fmt::format("checkpoint '{}' is corrupted: checksum mismatch", file.string()));
  in.clear();
  in.seekg(static_cast<std::streamoff>(kCheckpointHeaderBytes));
}

RestoredClock read_clock(CheckpointReader& r) {
  RestoredClock c;
  c.time = r.get<double>();
  c.step = r.get<std::int64_t>();
  c.dt = r.get<double>();
  c.build_time = r.get<double>();
  c.builds = r.get<std::int64_t>();
  c.length = r.get<double>();
  return c;
}

struct RestoredParticles {
  engine::ParticleStore p;  // without its run-and-tumble clocks
  std::vector<std::int64_t> run_index;
  std::vector<double> run_end;
};

// Every particle field, each array of `nmax` entries. A version 1 file has no unwrapping and
// no clocks: they start afresh.
RestoredParticles read_particles(CheckpointReader& r, std::uint32_t version, std::uint64_t nmax) {
  RestoredParticles out;
  engine::ParticleStore& p = out.p;
  p.position = r.get_vector<engine::Vec3>(nmax);
  p.velocity = r.get_vector<engine::Vec3>(nmax);
  p.omega = r.get_vector<engine::Vec3>(nmax);
  p.force = r.get_vector<engine::Vec3>(nmax);
  p.torque = r.get_vector<engine::Vec3>(nmax);
  p.displacement = r.get_vector<engine::Vec3>(nmax);
  p.external_force = r.get_vector<engine::Vec3>(nmax);
  p.radius = r.get_vector<double>(nmax);
  p.mass = r.get_vector<double>(nmax);
  p.inertia = r.get_vector<double>(nmax);
  p.id = r.get_vector<std::int64_t>(nmax);
  p.type = r.get_vector<std::int32_t>(nmax);
  p.active = r.get_vector<std::uint8_t>(nmax);
  const std::size_t n = p.position.size();
  if (version >= 2) {
    p.image = r.get_vector<engine::PeriodicImage>(nmax);
    p.nonaffine_before_build = r.get_vector<engine::Vec3>(nmax);
    out.run_index = r.get_vector<std::int64_t>(nmax);
    out.run_end = r.get_vector<double>(nmax);
    p.run_origin = r.get_vector<engine::Vec3>(nmax);
  } else {
    p.image.assign(n, engine::PeriodicImage{});
    p.nonaffine_before_build.assign(n, engine::Vec3{});
    out.run_index.assign(n, engine::TumbleClock::kNoRun);
    out.run_end.assign(n, 0.0);
    p.run_origin.assign(n, engine::Vec3{});
  }
  for (std::size_t s :
       {p.velocity.size(), p.omega.size(), p.force.size(), p.torque.size(), p.displacement.size(),
        p.external_force.size(), p.radius.size(), p.mass.size(), p.inertia.size(), p.id.size(),
        p.type.size(), p.active.size(), p.image.size(), p.nonaffine_before_build.size(),
        out.run_index.size(), out.run_end.size(), p.run_origin.size()})
    if (s != n || n != nmax) r.corrupt("particle arrays of different lengths");
  return out;
}

struct RestoredPairs {
  std::vector<std::uint32_t> i, j;
  std::vector<engine::Vec3> history;
};

// The pair list of `n` particles: indices in range, finite contact history.
RestoredPairs read_pairs(CheckpointReader& r, std::size_t n, std::uint64_t nmax) {
  const std::uint64_t pmax = 64 * nmax + 64;
  RestoredPairs out;
  out.i = r.get_vector<std::uint32_t>(pmax);
  out.j = r.get_vector<std::uint32_t>(pmax);
  out.history = r.get_vector<engine::Vec3>(pmax);
  if (out.j.size() != out.i.size() || out.history.size() != out.i.size())
    r.corrupt("pair arrays of different lengths");
  for (std::size_t k = 0; k < out.i.size(); ++k)
    if (out.i[k] >= n || out.j[k] >= n || !std::isfinite(norm2(out.history[k])))
      r.corrupt("pair index or contact history out of range");
  return out;
}

// A c(r)'s bins as put_correlation_bins wrote them, on a c(r) up to `r_max`: `bad` names the
// corruption when the sums and counts are not of one non-zero length or `valid` is false.
engine::VelocityCorrelation read_correlation_bins(CheckpointReader& r, double r_max, bool valid,
                                                  const char* bad) {
  auto sums = r.get_vector<double>(1 << 20);
  auto counts = r.get_vector<double>(1 << 20);
  if (sums.size() != counts.size() || sums.empty() || !valid) r.corrupt(bad);
  engine::VelocityCorrelation c(r_max, static_cast<int>(sums.size()));
  c.sums() = std::move(sums);
  c.counts() = std::move(counts);
  c.sample_count() = r.get<std::int32_t>();
  c.mean_square_sum() = r.get<double>();
  return c;
}

// The c(r) samples of a window that can move (format 2), on provisional bins up to r = 1
// until the c(r) sum gives their r_max (place_samples_on_bins).
std::vector<CorrelationSample> read_correlation_samples(CheckpointReader& r) {
  std::vector<CorrelationSample> out;
  const auto samples = r.get<std::uint64_t>();
  if (samples > (std::uint64_t{1} << 24)) r.corrupt("c(r) sample count out of range");
  for (std::uint64_t k = 0; k < samples; ++k) {
    CorrelationSample s;
    s.strain = r.get<double>();
    s.c = read_correlation_bins(r, 1.0, std::isfinite(s.strain), "c(r) samples");
    out.push_back(std::move(s));
  }
  return out;
}

// The earlier processes' timings (format 2).
TimingTotals read_timings(CheckpointReader& r) {
  TimingTotals t;
  for (std::int64_t* v : {&t.processes, &t.steps, &t.neighbor_builds}) *v = r.get<std::int64_t>();
  for (double* v : {&t.loop_seconds, &t.kernels.neighbor, &t.kernels.pair, &t.kernels.reduce,
                    &t.kernels.integrate, &t.kernels.output, &t.team_waits.after_opening,
                    &t.team_waits.after_pairs, &t.team_waits.at_end, &t.team_waits.team_seconds})
    *v = r.get<double>();
  check_restored_timings(r, t);
  return t;
}

// Each c(r) sample, one sample on the bins of the c(r) sum.
void place_samples_on_bins(const CheckpointReader& r, RunState& state) {
  const double r_max = state.correlation.r_max();
  for (CorrelationSample& s : state.correlation_samples) {
    if (s.c.bins() != state.correlation.bins() || s.c.sample_count() != 1)
      r.corrupt("c(r) samples do not match the c(r) bins");
    auto sample_sums = std::move(s.c.sums());
    auto sample_counts = std::move(s.c.counts());
    const double msq = s.c.mean_square_sum();
    s.c = engine::VelocityCorrelation(r_max, static_cast<int>(sample_sums.size()));
    s.c.sums() = std::move(sample_sums);
    s.c.counts() = std::move(sample_counts);
    s.c.sample_count() = 1;
    s.c.mean_square_sum() = msq;
  }
}

// The run loop's bookkeeping, as put_run_state wrote it; format 1 has neither c(r) samples nor
// timings.
RunState read_run_state(CheckpointReader& r, std::uint32_t version) {
  RunState state;
  if (version >= 2) {
    state.correlation_samples = read_correlation_samples(r);
    state.timings = read_timings(r);
  }
  state.vtk_frames = r.get<std::int64_t>();
  state.render_frames = r.get<std::int64_t>();
  const double r_max = r.get<double>();
  state.correlation =
      read_correlation_bins(r, r_max, r_max > 0.0 && std::isfinite(r_max), "correlation arrays");
  place_samples_on_bins(r, state);
  return state;
}

// Each particle's run-and-tumble clock from its stored run index and run end, once checked.
void restore_tumble_clocks(const CheckpointReader& r, const engine::Parameters& prm,
                           RestoredParticles& particles, double time) {
  const engine::Activity activity(prm.active, static_cast<std::uint64_t>(prm.system.seed),
                                  prm.shear.rate);
  engine::ParticleStore& p = particles.p;
  check_restored_runs(r, activity, p, particles.run_index, particles.run_end, time);
  p.tumble.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    p.tumble[i] = activity.restored_clock(p.id[i], particles.run_index[i], particles.run_end[i]);
}

std::unique_ptr<engine::Simulation> restore_simulation(const engine::Parameters& params,
                                                       const RestoredClock& clock,
                                                       engine::ParticleStore p,
                                                       RestoredPairs pairs) {
  const std::size_t n = p.size();
  engine::Parameters prm = params;
  prm.run.dt = clock.dt;
  prm.run.force = true;  // the time step was accepted when the run started
  auto sim = std::make_unique<engine::Simulation>(prm, std::move(p), clock.length);
  sim->pairs().assign(std::move(pairs.i), std::move(pairs.j), std::move(pairs.history), n,
                      clock.builds);
  sim->set_clock(clock.time, clock.step);
  sim->set_build_time(clock.build_time);
  return sim;
}

}  // namespace

LoadedCheckpoint read_checkpoint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot read checkpoint '{}'", file.string()));
  const CheckpointHeader header = read_header(in, file);
  verify_checksum(in, file, header);

  CheckpointReader r(in, header.size, file.string());
  LoadedCheckpoint out;
  out.params = parse_config(r.get_string(), file.string() + " (embedded config)", {});
  if (checkpoint_physics_hash(out.params, header.version) != header.hash)
    r.corrupt("config hash mismatch");
  const RestoredClock clock = read_clock(r);
  const auto nmax = static_cast<std::uint64_t>(out.params.system.n);
  RestoredParticles particles = read_particles(r, header.version, nmax);
  RestoredPairs pairs = read_pairs(r, particles.p.size(), nmax);
  out.state = read_run_state(r, header.version);
  if (!r.done()) r.corrupt("trailing bytes");

  check_restored_clock(r, out.params, clock, out.state);
  check_restored_state(r, out.params, particles.p, clock.length, clock.dt);
  restore_tumble_clocks(r, out.params, particles, clock.time);
  out.sim = restore_simulation(out.params, clock, std::move(particles.p), std::move(pairs));
  return out;
}

}  // namespace densa::io
