// Writing one output frame as .vtu (appended, zlib, UInt64 headers) with N particles and ~3N
// contacts, 10% of them across a boundary. Reports the file size as well as the time.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>

#include <benchmark/benchmark.h>

#include "io/frames.hpp"
#include "io/vtk_writer.hpp"

namespace {

namespace fs = std::filesystem;
using densa::io::Frame;
using densa::io::Vec3d;

// Random particles at volume fraction 0.55, radii 0.5 / 0.7, and 3N pairs between a particle
// and a neighbour at contact distance; one pair in ten wraps around the x boundary.
Frame synthetic_frame(std::size_t n) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double volume = static_cast<double>(n) * 4.0 / 3.0 * std::numbers::pi * 0.6 * 0.6 * 0.6;
  const double l = std::cbrt(volume / 0.55);
  Frame f;
  f.time = 123.0;
  f.strain = 1.25;
  f.box = {l, 0.25 * l};
  auto& p = f.particles;
  auto random_vec = [&](double scale) {
    return Vec3d{scale * (unit(rng) - 0.5), scale * (unit(rng) - 0.5), scale * (unit(rng) - 0.5)};
  };
  for (std::size_t k = 0; k < n; ++k) {
    p.position.push_back({l * unit(rng), l * unit(rng), l * unit(rng)});
    p.velocity.push_back(random_vec(1.0));
    p.nonaffine_velocity.push_back(random_vec(0.1));
    p.unwrapped.push_back(p.position.back());
    p.nonaffine_displacement.push_back(random_vec(1.0));
    p.omega.push_back(random_vec(1.0));
    p.force.push_back(random_vec(10.0));
    p.torque.push_back(random_vec(1.0));
    p.active_direction.push_back(k % 5 == 0 ? Vec3d{0.0, 0.0, 1.0} : Vec3d{0.0, 0.0, 0.0});
    p.radius.push_back(k % 2 ? 0.7 : 0.5);
    p.id.push_back(static_cast<std::int64_t>(k));
    p.type.push_back(static_cast<std::int32_t>(k % 2));
    p.active.push_back(k % 5 == 0 ? 1 : 0);
    p.coordination.push_back(static_cast<std::int32_t>(rng() % 8));
  }
  auto& c = f.contacts;
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  for (std::size_t k = 0; k < 3 * n; ++k) {
    const std::size_t i = pick(rng);
    const std::size_t j = pick(rng);
    const Vec3d r = random_vec(1.2);
    const bool wraps = k % 10 == 0;
    Vec3d pj = p.position[i];
    for (int d = 0; d < 3; ++d) pj[d] -= r[d];
    if (wraps) pj[0] += l;
    c.position_i.push_back(p.position[i]);
    c.position_j.push_back(pj);
    c.separation.push_back(r);
    c.force.push_back(random_vec(1.0));
    c.fn.push_back(unit(rng));
    c.ft.push_back(0.3 * unit(rng));
    c.overlap.push_back(0.01 * unit(rng));
    c.sliding.push_back(k % 7 == 0 ? 1 : 0);
    c.lubrication_only.push_back(0);
    c.i.push_back(static_cast<std::int64_t>(i));
    c.j.push_back(static_cast<std::int64_t>(j));
  }
  return f;
}

struct BenchDir {
  fs::path path = fs::temp_directory_path() / ("densa_vtk_bench_" + std::to_string(::getpid()));
  BenchDir() { fs::create_directories(path); }
  ~BenchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

void report(benchmark::State& state, const fs::path& file, std::size_t n) {
  state.counters["file_MB"] = static_cast<double>(fs::file_size(file)) / 1e6;
  state.counters["particles_per_s"] =
      benchmark::Counter(static_cast<double>(n) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}

void BM_WriteParticlesVtu(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Frame f = synthetic_frame(n);
  BenchDir dir;
  const fs::path file = dir.path / "particles.vtu";
  for (auto _ : state) densa::io::write_particles_vtu(f, file);
  report(state, file, n);
}

void BM_WriteContactsVtu(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Frame f = synthetic_frame(n);
  BenchDir dir;
  const fs::path file = dir.path / "contacts.vtu";
  for (auto _ : state) densa::io::write_contacts_vtu(f, file, false);
  report(state, file, n);
}

void BM_WriteBoxVtu(benchmark::State& state) {
  const Frame f = synthetic_frame(10);
  BenchDir dir;
  const fs::path file = dir.path / "box.vtu";
  for (auto _ : state) densa::io::write_box_vtu(f, file);
}

// The run loop's call: three .vtu files and three .pvd rewrites.
void BM_WriteSeriesFrame(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Frame f = synthetic_frame(n);
  BenchDir dir;
  densa::io::VtkSeriesWriter writer(dir.path, false);
  for (auto _ : state) {
    writer.write(f);
    f.strain += 0.01;
  }
  state.counters["frames"] = static_cast<double>(writer.frames_written());
}

}  // namespace

BENCHMARK(BM_WriteParticlesVtu)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WriteContactsVtu)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WriteBoxVtu)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WriteSeriesFrame)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
