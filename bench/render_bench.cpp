// One force-chain frame at 1600x1200 through OSMesa, PNG written: N = 1000 random spheres
// in a phi ~ 0.55 bidisperse box and ~3000 contact segments between near neighbours.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cmath>
#include <ctime>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>

#include "render/offscreen_renderer.hpp"
#include "render/render_options.hpp"
#include "render/scene.hpp"

namespace {

using densa::render::ForceChainScene;

// CPU seconds of the whole process, llvmpipe's worker threads included.
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

ForceChainScene random_scene(int n_spheres, int n_segments) {
  std::mt19937_64 rng(42);
  ForceChainScene scene;
  // phi = 0.55 with radii 1 and 1.4 in equal numbers.
  const double volume = n_spheres * 0.5 * (4.0 / 3.0) * std::numbers::pi * (1.0 + 1.4 * 1.4 * 1.4);
  scene.box_length = std::cbrt(volume / 0.55);
  scene.box_offset = 0.3 * scene.box_length;
  scene.strain = 1.4;
  scene.label = "φ = 0.55   C_a = 0.2   F_a = 0.5   τ_p = 1   μ_p = 1";
  std::uniform_real_distribution<double> u(0.0, scene.box_length);
  for (int k = 0; k < n_spheres; ++k) {
    scene.spheres.push_back({{u(rng), u(rng), u(rng)}, k % 2 ? 1.4 : 1.0, k % 5 == 0});
  }
  std::uniform_int_distribution<int> pick(0, n_spheres - 1);
  std::uniform_real_distribution<double> dir(-1.0, 1.0);
  std::exponential_distribution<double> force(1.0 / 0.15);  // mean 0.15, some above the cap
  for (int k = 0; k < n_segments; ++k) {
    const auto& a = scene.spheres[static_cast<std::size_t>(pick(rng))].centre;
    double d[3] = {dir(rng), dir(rng), dir(rng)};
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) + 1e-12;
    const double len = 2.2;
    scene.segments.push_back(
        {a, {a[0] + len * d[0] / n, a[1] + len * d[1] / n, a[2] + len * d[2] / n}, force(rng)});
  }
  return scene;
}

void BM_RenderForceChainPng(benchmark::State& state) {
  static densa::render::OffscreenRenderer renderer(1600, 1200);
  const ForceChainScene scene = random_scene(1000, 3000);
  densa::render::RenderOptions options;
  options.particles = state.range(0) != 0;
  const std::string png = (std::filesystem::temp_directory_path() /
                           ("densa_render_bench_" + std::to_string(::getpid()) + ".png"))
                              .string();
  renderer.render_png(scene, options, png);  // warm-up: shader compilation
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) renderer.render_png(scene, options, png);
  state.counters["process_cpu_s"] =
      benchmark::Counter(process_cpu_seconds() - cpu0, benchmark::Counter::kAvgIterations);
  state.counters["segments"] = static_cast<double>(scene.segments.size());
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(png));
  std::filesystem::remove(png);
}
BENCHMARK(BM_RenderForceChainPng)
    ->ArgName("particles")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
