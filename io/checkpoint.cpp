#include "io/checkpoint.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "engine/errors.hpp"
#include "engine/parallel/huge_pages.hpp"
#include "engine/state/packing.hpp"
#include "io/config.hpp"

namespace densa::io {

namespace {

constexpr char kMagic[8] = {'D', 'E', 'N', 'S', 'A', 'C', 'K', 'P'};
constexpr std::uint32_t kEndianMark = 0x01020304;

constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8 + 8 + 8;
constexpr std::size_t kChunkBytes = std::size_t{1} << 20;

// Streams the payload to a file descriptor through a 1 MiB buffer, hashing it on the way: a
// checkpoint of 10^6 particles (~370 MB) never exists in memory as a second copy.
class Writer {
 public:
  Writer(int fd, std::string file) : fd_(fd), file_(std::move(file)) { buf_.reserve(kChunkBytes); }
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    if (!v.empty()) bytes(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes(s.data(), s.size());
  }
  void flush() {
    write_all(buf_.data(), buf_.size());
    buf_.clear();
  }
  std::uint64_t size() const { return size_; }
  std::uint64_t checksum() const { return hash_; }
  void write_all(const char* data, std::size_t n) {
    std::size_t done = 0;
    while (done < n) {
      const ssize_t k = ::write(fd_, data + done, n - done);
      if (k <= 0) throw InputError(fmt::format("write failed for '{}'", file_));
      done += static_cast<std::size_t>(k);
    }
  }

 private:
  void bytes(const char* data, std::size_t n) {
    hash_ = fnv1a_update(hash_, data, n);
    size_ += n;
    while (n > 0) {
      const std::size_t take = std::min(n, kChunkBytes - buf_.size());
      buf_.insert(buf_.end(), data, data + take);
      data += take;
      n -= take;
      if (buf_.size() == kChunkBytes) flush();
    }
  }
  int fd_;
  std::string file_;
  std::vector<char> buf_;
  std::uint64_t hash_ = kFnv1aOffset;
  std::uint64_t size_ = 0;
};

// Parses the payload straight from the file (after its checksum was verified), so the only
// large allocations are the arrays themselves; a length is checked against the bytes left
// before anything is allocated for it.
class Reader {
 public:
  Reader(std::istream& in, std::uint64_t size, std::string file)
      : in_(in), left_(size), file_(std::move(file)) {}
  template <class T>
  T get() {
    T v;
    read(reinterpret_cast<char*>(&v), sizeof(T));
    return v;
  }
  template <class T>
  std::vector<T> get_vector(std::uint64_t expected_max) {
    const auto n = get<std::uint64_t>();
    if (n > expected_max) corrupt("array length out of range");
    if (n > left_ / sizeof(T)) corrupt("unexpected end of data");
    std::vector<T> v;
    engine::resize_on_huge_pages(v, n);
    if (n) read(reinterpret_cast<char*>(v.data()), n * sizeof(T));
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    if (n > left_) corrupt("unexpected end of data");
    std::string s(n, '\0');
    read(s.data(), n);
    return s;
  }
  bool done() const { return left_ == 0; }
  [[noreturn]] void corrupt(const std::string& what) const {
    throw InputError(fmt::format("checkpoint '{}' is corrupted: {}", file_, what));
  }

 private:
  void read(char* out, std::uint64_t n) {
    if (n > left_) corrupt("unexpected end of data");
    in_.read(out, static_cast<std::streamsize>(n));
    if (!in_) corrupt("unexpected end of data");
    left_ -= n;
  }
  std::istream& in_;
  std::uint64_t left_;
  std::string file_;
};

// A checkpoint whose checksum matches can still hold a state the engine cannot step from
// (written by a broken build, or crafted): the engine assumes what is checked here.
void check_restored_state(const Reader& r, const engine::Parameters& prm,
                          const engine::ParticleStore& p, double length, double dt) {
  try {
    engine::Simulation::validate(prm);
  } catch (const InputError& e) {
    r.corrupt(fmt::format("embedded config: {}", e.what()));
  }
  const double expected = engine::box_length_for(prm.system);
  if (!(std::abs(length - expected) <= 1e-9 * expected)) r.corrupt("box length does not match");
  if (!std::isfinite(dt)) r.corrupt("time step out of range");
  const std::size_t n = p.size();
  std::vector<bool> seen(n, false);
  auto finite = [](const engine::Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const engine::Vec3& x = p.position[i];
    if (!(x.x >= 0.0 && x.x < length && x.y >= 0.0 && x.y < length && x.z >= 0.0 && x.z < length))
      r.corrupt(fmt::format("particle {} is outside the box", i));
    if (!finite(p.velocity[i]) || !finite(p.omega[i]) || !finite(p.force[i]) ||
        !finite(p.torque[i]) || !finite(p.displacement[i]) || !finite(p.external_force[i]))
      r.corrupt(fmt::format("particle {} has a non-finite velocity, force or displacement", i));
    if (p.radius[i] != prm.system.radius_small && p.radius[i] != prm.system.radius_large)
      r.corrupt(fmt::format("particle {} has a radius the config does not have", i));
    if (!(p.mass[i] > 0.0 && std::isfinite(p.mass[i]) && p.inertia[i] > 0.0 &&
          std::isfinite(p.inertia[i])))
      r.corrupt(fmt::format("particle {} has a non-positive mass or inertia", i));
    // Mass and inertia follow from the radius and the config's density (m = 4/3 pi rho a^3,
    // I = 2/5 m a^2): a file that says otherwise is not this run's.
    const double a = p.radius[i];
    const double m = engine::sphere_mass(prm.system.density, a);
    const double inertia = engine::sphere_inertia(m, a);
    if (!(std::abs(p.mass[i] - m) <= 1e-12 * m &&
          std::abs(p.inertia[i] - inertia) <= 1e-12 * inertia))
      r.corrupt(
          fmt::format("particle {} has a mass or inertia its radius and system.density do "
                      "not give",
                      i));
    // The next step must not carry it across more than half the box.
    const double reach = dt * (norm(p.velocity[i]) +
                               dt * (norm(p.force[i]) + norm(p.external_force[i])) / p.mass[i]);
    if (!(reach < 0.5 * length)) r.corrupt(fmt::format("particle {} moves too fast", i));
    const std::int64_t id = p.id[i];
    if (id < 0 || static_cast<std::uint64_t>(id) >= n || seen[static_cast<std::size_t>(id)])
      r.corrupt("particle ids are not a permutation of 0..n-1");
    seen[static_cast<std::size_t>(id)] = true;
    if ((p.type[i] != 0 && p.type[i] != 1) || p.active[i] > 1)
      r.corrupt(fmt::format("particle {} has an unknown type or activity flag", i));
  }
}

// The unwrapping and the run-and-tumble clocks (format version 2): numbers the engine can go
// on from. A run index is one the clock could hold by `time` (no run, or one of at most 2^52).
void check_restored_runs(const Reader& r, const engine::Activity& activity,
                         const engine::ParticleStore& p, const std::vector<std::int64_t>& run_index,
                         const std::vector<double>& run_end, double time) {
  constexpr auto kRunMax = static_cast<std::int64_t>(0x1p52);
  auto finite = [](const engine::Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
  };
  auto count = [](double c) { return std::abs(c) <= 0x1p52 && std::nearbyint(c) == c; };
  const double runs = activity.runs_since_start(time);
  // A Poisson clock adds up its runs from its last one: it must not be far behind (or, for an
  // active particle once the activity is on, have none), else the next step would add up to
  // 2^52 of them.
  const bool poisson_on = activity.poisson() && activity.on_at(time);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const engine::PeriodicImage& m = p.image[i];
    if (!count(m.x) || !count(m.y) || !count(m.z))
      r.corrupt(fmt::format("particle {} has an image count out of range", i));
    if (!finite(p.nonaffine_before_build[i]) || !finite(p.run_origin[i]))
      r.corrupt(fmt::format("particle {} has a non-finite displacement or run origin", i));
    const std::int64_t k = run_index[i];
    if (k == engine::TumbleClock::kNoRun) {
      if (poisson_on && p.active[i])
        r.corrupt(fmt::format("active particle {} has no run-and-tumble clock", i));
      continue;
    }
    if (k < -kRunMax || k > kRunMax || !std::isfinite(run_end[i]) ||
        (activity.poisson() && (k < 0 || !(run_end[i] > runs - 1.0))))
      r.corrupt(fmt::format("particle {} has a run-and-tumble clock out of range", i));
  }
}

}  // namespace

std::uint64_t checkpoint_physics_hash(const engine::Parameters& p, std::uint32_t version) {
  // Version 1 knew neither active.clock nor active.zero_net_force (its configs parse with
  // their defaults).
  if (version == 1) return physics_hash(p, {"active.clock", "active.zero_net_force"});
  return physics_hash(p);
}

void write_checkpoint(const std::filesystem::path& file, const engine::Simulation& sim,
                      const RunState& state, const std::filesystem::path& previous) {
  const auto& p = sim.particles();
  const std::filesystem::path tmp = file.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw InputError(fmt::format("cannot write checkpoint '{}'", tmp.string()));
  try {
    Writer w(fd, tmp.string());
    // The header's size and checksum are known at the end: a placeholder first.
    const std::string placeholder(kHeaderBytes, '\0');
    w.write_all(placeholder.data(), placeholder.size());
    w.put_string(config_to_toml(sim.params()));
    w.put<double>(sim.time());
    w.put<std::int64_t>(sim.step_count());
    w.put<double>(sim.dt());
    w.put<double>(sim.time() - sim.time_since_build());
    w.put<std::int64_t>(sim.neighbor_builds());
    w.put<double>(sim.box().length());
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
    w.put_vector(sim.pairs().first());
    w.put_vector(sim.pairs().second());
    w.put_vector(sim.pairs().history());
    // Format 2: the c(r) samples of a window that can move, and the earlier timings.
    w.put<std::uint64_t>(state.correlation_samples.size());
    for (const CorrelationSample& s : state.correlation_samples) {
      auto c = s.c;
      w.put<double>(s.strain);
      w.put_vector(c.sums());
      w.put_vector(c.counts());
      w.put<std::int32_t>(c.sample_count());
      w.put<double>(c.mean_square_sum());
    }
    const TimingTotals& t = state.timings;
    for (const std::int64_t v : {t.processes, t.steps, t.neighbor_builds}) w.put<std::int64_t>(v);
    for (const double v :
         {t.loop_seconds, t.kernels.neighbor, t.kernels.pair, t.kernels.reduce, t.kernels.integrate,
          t.kernels.output, t.team_waits.after_opening, t.team_waits.after_pairs,
          t.team_waits.at_end, t.team_waits.team_seconds})
      w.put<double>(v);
    w.put<std::int64_t>(state.vtk_frames);
    w.put<std::int64_t>(state.render_frames);
    auto corr = state.correlation;
    w.put<double>(corr.r_max());
    w.put_vector(corr.sums());
    w.put_vector(corr.counts());
    w.put<std::int32_t>(corr.sample_count());
    w.put<double>(corr.mean_square_sum());

    w.flush();

    std::string header(kMagic, 8);
    auto append = [&](auto v) { header.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
    append(kCheckpointVersion);
    append(kEndianMark);
    append(checkpoint_physics_hash(sim.params(), kCheckpointVersion));
    append(w.size());
    append(w.checksum());
    if (::pwrite(fd, header.data(), header.size(), 0) != static_cast<ssize_t>(header.size()))
      throw InputError(fmt::format("write failed for '{}'", tmp.string()));
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::fsync(fd);
  ::close(fd);
  std::error_code ec;
  if (!previous.empty() && std::filesystem::exists(file, ec))
    std::filesystem::rename(file, previous);
  std::filesystem::rename(tmp, file);
  // The renames on disk too: after a power cut the directory names the files that were written.
  const std::filesystem::path dir = file.has_parent_path() ? file.parent_path() : ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

LoadedCheckpoint read_checkpoint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot read checkpoint '{}'", file.string()));
  std::error_code ec;
  const std::uintmax_t file_bytes = std::filesystem::file_size(file, ec);
  if (ec) throw InputError(fmt::format("cannot read checkpoint '{}'", file.string()));
  char head[kHeaderBytes];
  if (file_bytes < kHeaderBytes || !in.read(head, kHeaderBytes))
    throw InputError(
        fmt::format("checkpoint '{}' is truncated ({} bytes)", file.string(), file_bytes));
  if (std::memcmp(head, kMagic, 8) != 0)
    throw InputError(fmt::format("'{}' is not a densa checkpoint (bad magic)", file.string()));
  std::uint32_t version, endian;
  std::uint64_t hash, size, sum;
  std::memcpy(&version, head + 8, 4);
  std::memcpy(&endian, head + 12, 4);
  std::memcpy(&hash, head + 16, 8);
  std::memcpy(&size, head + 24, 8);
  std::memcpy(&sum, head + 32, 8);
  if (endian != kEndianMark)
    throw InputError(
        fmt::format("checkpoint '{}' was written on a machine of other endianness", file.string()));
  if (version < kOldestCheckpointVersion || version > kCheckpointVersion)
    throw InputError(
        fmt::format("checkpoint '{}' has format version {}, this densa reads versions {} to {}",
                    file.string(), version, kOldestCheckpointVersion, kCheckpointVersion));
  if (file_bytes - kHeaderBytes != size)
    throw InputError(fmt::format("checkpoint '{}' is truncated: {} payload bytes, header says {}",
                                 file.string(), file_bytes - kHeaderBytes, size));
  // First pass: the checksum, chunk by chunk. Second pass: parse.
  {
    std::vector<char> chunk(static_cast<std::size_t>(std::min<std::uint64_t>(size, kChunkBytes)));
    std::uint64_t h = kFnv1aOffset, left = size;
    while (left > 0) {
      const auto take = static_cast<std::size_t>(std::min<std::uint64_t>(left, kChunkBytes));
      if (!in.read(chunk.data(), static_cast<std::streamsize>(take)))
        throw InputError(fmt::format("checkpoint '{}' is truncated", file.string()));
      h = fnv1a_update(h, chunk.data(), take);
      left -= take;
    }
    if (h != sum)
      throw InputError(
          fmt::format("checkpoint '{}' is corrupted: checksum mismatch", file.string()));
  }
  in.clear();
  in.seekg(static_cast<std::streamoff>(kHeaderBytes));

  Reader r(in, size, file.string());
  LoadedCheckpoint out;
  out.params = parse_config(r.get_string(), file.string() + " (embedded config)", {});
  if (checkpoint_physics_hash(out.params, version) != hash) r.corrupt("config hash mismatch");
  const double time = r.get<double>();
  const auto step = r.get<std::int64_t>();
  const double dt = r.get<double>();
  const double build_time = r.get<double>();
  const auto builds = r.get<std::int64_t>();
  const double length = r.get<double>();
  const std::uint64_t nmax = static_cast<std::uint64_t>(out.params.system.n);
  engine::ParticleStore p;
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
  std::vector<std::int64_t> run_index;
  std::vector<double> run_end;
  if (version >= 2) {
    p.image = r.get_vector<engine::PeriodicImage>(nmax);
    p.nonaffine_before_build = r.get_vector<engine::Vec3>(nmax);
    run_index = r.get_vector<std::int64_t>(nmax);
    run_end = r.get_vector<double>(nmax);
    p.run_origin = r.get_vector<engine::Vec3>(nmax);
  } else {
    p.image.assign(n, engine::PeriodicImage{});
    p.nonaffine_before_build.assign(n, engine::Vec3{});
    run_index.assign(n, engine::TumbleClock::kNoRun);
    run_end.assign(n, 0.0);
    p.run_origin.assign(n, engine::Vec3{});
  }
  for (std::size_t s :
       {p.velocity.size(), p.omega.size(), p.force.size(), p.torque.size(), p.displacement.size(),
        p.external_force.size(), p.radius.size(), p.mass.size(), p.inertia.size(), p.id.size(),
        p.type.size(), p.active.size(), p.image.size(), p.nonaffine_before_build.size(),
        run_index.size(), run_end.size(), p.run_origin.size()})
    if (s != n || n != nmax) r.corrupt("particle arrays of different lengths");
  const std::uint64_t pmax = 64 * nmax + 64;
  auto pi = r.get_vector<std::uint32_t>(pmax);
  auto pj = r.get_vector<std::uint32_t>(pmax);
  auto xi = r.get_vector<engine::Vec3>(pmax);
  if (pj.size() != pi.size() || xi.size() != pi.size())
    r.corrupt("pair arrays of different lengths");
  for (std::size_t k = 0; k < pi.size(); ++k)
    if (pi[k] >= n || pj[k] >= n || !std::isfinite(norm2(xi[k])))
      r.corrupt("pair index or contact history out of range");
  if (version >= 2) {
    const auto samples = r.get<std::uint64_t>();
    if (samples > (std::uint64_t{1} << 24)) r.corrupt("c(r) sample count out of range");
    for (std::uint64_t k = 0; k < samples; ++k) {
      CorrelationSample s;
      s.strain = r.get<double>();
      auto sample_sums = r.get_vector<double>(1 << 20);
      auto sample_counts = r.get_vector<double>(1 << 20);
      if (sample_sums.size() != sample_counts.size() || sample_sums.empty() ||
          !std::isfinite(s.strain))
        r.corrupt("c(r) samples");
      s.c = engine::VelocityCorrelation(1.0, static_cast<int>(sample_sums.size()));
      s.c.sums() = std::move(sample_sums);
      s.c.counts() = std::move(sample_counts);
      s.c.sample_count() = r.get<std::int32_t>();
      s.c.mean_square_sum() = r.get<double>();
      out.state.correlation_samples.push_back(std::move(s));
    }
    TimingTotals& t = out.state.timings;
    for (std::int64_t* v : {&t.processes, &t.steps, &t.neighbor_builds}) *v = r.get<std::int64_t>();
    for (double* v : {&t.loop_seconds, &t.kernels.neighbor, &t.kernels.pair, &t.kernels.reduce,
                      &t.kernels.integrate, &t.kernels.output, &t.team_waits.after_opening,
                      &t.team_waits.after_pairs, &t.team_waits.at_end, &t.team_waits.team_seconds})
      *v = r.get<double>();
    constexpr std::int64_t kMax = std::int64_t{1} << 62;
    for (const std::int64_t v : {t.processes, t.steps, t.neighbor_builds})
      if (v < 0 || v > kMax) r.corrupt("timings out of range");
    for (const double v :
         {t.loop_seconds, t.kernels.neighbor, t.kernels.pair, t.kernels.reduce, t.kernels.integrate,
          t.kernels.output, t.team_waits.after_opening, t.team_waits.after_pairs,
          t.team_waits.at_end, t.team_waits.team_seconds})
      if (!(v >= 0.0 && std::isfinite(v))) r.corrupt("timings out of range");
  }
  out.state.vtk_frames = r.get<std::int64_t>();
  out.state.render_frames = r.get<std::int64_t>();
  const double r_max = r.get<double>();
  auto sums = r.get_vector<double>(1 << 20);
  auto counts = r.get_vector<double>(1 << 20);
  if (sums.size() != counts.size() || sums.empty() || !(r_max > 0.0) || !std::isfinite(r_max))
    r.corrupt("correlation arrays");
  out.state.correlation = engine::VelocityCorrelation(r_max, static_cast<int>(sums.size()));
  out.state.correlation.sums() = std::move(sums);
  out.state.correlation.counts() = std::move(counts);
  out.state.correlation.sample_count() = r.get<std::int32_t>();
  out.state.correlation.mean_square_sum() = r.get<double>();
  for (CorrelationSample& s : out.state.correlation_samples) {
    if (s.c.bins() != out.state.correlation.bins() || s.c.sample_count() != 1)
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
  if (!r.done()) r.corrupt("trailing bytes");
  if (!(length > 0.0) || !(dt > 0.0) || step < 0) r.corrupt("clock or box out of range");
  // Counters the run goes on incrementing: one near the int64 limit would overflow (the
  // fuzzer's neighbour build count of 2^63 - 1). 2^62 is more than any run reaches (runs are
  // limited to 10^12 steps: Simulation::validate).
  constexpr std::int64_t kCounterMax = std::int64_t{1} << 62;
  if (step > kCounterMax) r.corrupt("step count out of range");
  if (builds < 0 || builds > kCounterMax) r.corrupt("neighbour build count out of range");
  if (out.state.vtk_frames < 0 || out.state.vtk_frames > kCounterMax ||
      out.state.render_frames < 0 || out.state.render_frames > kCounterMax)
    r.corrupt("frame counters out of range");
  if (!std::isfinite(time) || !(build_time >= 0.0 && build_time <= time) ||
      out.state.correlation.sample_count() < 0)
    r.corrupt("clock or box out of range");
  // The engine's clock is t = step dt (Simulation::advance): a restored time that is not would
  // jump at the next step, past the run-and-tumble clocks checked at `time` below (the fuzzer's
  // Poisson clock that then added up 2^52 runs in one step).
  if (time != static_cast<double>(step) * dt) r.corrupt("time is not step count x time step");
  // The run-and-tumble index floor((time - start) / tau_p + phase) is an int64
  // (engine/physics/activity.hpp): a clock that many persistence times from the activity's start is
  // not a run's (the fuzzer's 1.25e19 tumbles).
  {
    const engine::Activity activity(out.params.active, 0, out.params.shear.rate);
    const double next = (static_cast<double>(step) + 1.0) * dt;  // the next step's clock
    if (!activity.counts_tumbles_at(time) || !activity.counts_tumbles_at(next))
      r.corrupt("clock out of range for active.persistence and active.start_strain");
  }
  check_restored_state(r, out.params, p, length, dt);
  {
    const engine::Activity activity(out.params.active,
                                    static_cast<std::uint64_t>(out.params.system.seed),
                                    out.params.shear.rate);
    check_restored_runs(r, activity, p, run_index, run_end, time);
    p.tumble.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      p.tumble[i] = activity.restored_clock(p.id[i], run_index[i], run_end[i]);
  }

  engine::Parameters prm = out.params;
  prm.run.dt = dt;
  prm.run.force = true;  // the time step was accepted when the run started
  out.sim = std::make_unique<engine::Simulation>(prm, std::move(p), length);
  out.sim->pairs().assign(std::move(pi), std::move(pj), std::move(xi), n, builds);
  out.sim->set_clock(time, step);
  out.sim->set_build_time(build_time);
  return out;
}

}  // namespace densa::io

namespace densa::io {

std::filesystem::path checkpoint_file(const std::filesystem::path& dir) {
  return dir / "checkpoint.bin";
}
std::filesystem::path previous_checkpoint_file(const std::filesystem::path& dir) {
  return dir / "checkpoint.prev.bin";
}

LoadedCheckpoint read_run_checkpoint(const std::filesystem::path& dir, std::ostream& warn,
                                     bool& from_previous) {
  const std::filesystem::path newest = checkpoint_file(dir),
                              previous = previous_checkpoint_file(dir);
  from_previous = false;
  std::error_code ec;
  std::string newest_error;
  if (!std::filesystem::exists(newest, ec) && !std::filesystem::exists(previous, ec))
    throw InputError(
        fmt::format("cannot resume '{}': it holds no checkpoint ('{}'); `densa run CONFIG --out {} "
                    "--overwrite` starts the run again",
                    dir.string(), newest.string(), dir.string()));
  try {
    return read_checkpoint(newest);
  } catch (const InputError& e) {
    if (!std::filesystem::exists(previous, ec)) throw;
    newest_error = e.what();
  }
  try {
    LoadedCheckpoint ck = read_checkpoint(previous);
    warn << fmt::format(
        "densa: warning: {}; resuming from the checkpoint before it, '{}' (step {}, strain "
        "{:.6g})\n",
        newest_error, previous.string(), ck.sim->step_count(), ck.sim->strain());
    warn.flush();
    from_previous = true;
    return ck;
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}; and the checkpoint before it: {}", newest_error, e.what()));
  }
}

}  // namespace densa::io
