// The step loop of `densa run` and `densa resume`: steps the simulation to the target strain and
// drives every observer at its cadence (thermo, analysis, VTK, renders, checkpoints), then
// writes summary.json and prints the end-of-run summary. Cadences are in strain (in time when
// shear.rate = 0), converted once to whole numbers of steps.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <ostream>

#include "engine/simulation.hpp"
#include "io/checkpoint.hpp"
#include "io/frames.hpp"

namespace densa::app {

// Draws one force-chain picture of `frame` into `png` (the render module provides it).
using RenderHook = std::function<void(const io::Frame& frame, const engine::Parameters& p,
                                      const std::filesystem::path& png)>;

struct RunContext {
  std::filesystem::path dir;
  std::unique_ptr<engine::Simulation> sim;
  io::RunState state;
  bool resumed = false;
  int threads = 1;
  RenderHook render;
  std::ostream* log = nullptr;
};

// Returns the process exit code: 0, or 3 after a physical failure (diagnostic written).
int run_loop(RunContext& ctx);

// Steps per output interval for a cadence `every` (strain; 0 = off -> 0).
std::int64_t steps_per_interval(const engine::Parameters& p, double dt, double every);

}  // namespace densa::app
