// The step loop of `densa run` and `densa resume`: steps the simulation to the target strain and
// drives every observer at its cadence (thermo, analysis, VTK, renders, checkpoints), then
// writes summary.json and prints the end-of-run summary. Cadences are in strain (in time when
// shear.rate = 0), converted once to whole numbers of steps. Between observed steps the steps
// go in batches of about a quarter of a second (their bits do not depend on the batching):
// after each, a checkpoint if output.checkpoint_minutes have passed since the last one, the
// progress line, and a look at SIGTERM/SIGINT (app/stop_signal.hpp).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <ostream>

#include "app/run_log.hpp"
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
  engine::Parameters config;  // the config as run, written to DIR/config.toml
  io::RunState state;
  bool resumed = false;
  // The newest checkpoint could not be read (the resume started from the previous one): the
  // first checkpoint written replaces it instead of moving it over the previous one.
  bool newest_checkpoint_unreadable = false;
  int threads = 1;
  RenderHook render;
  RunLog* log = nullptr;  // the console and DIR/log.txt
};

// Returns the process exit code: 0; 3 after a physical failure (diagnostic written); 4 after
// SIGTERM or SIGINT (checkpoint, rows so far and summary written; `densa resume` continues).
int run_loop(RunContext& ctx);

// Steps per output interval for a cadence `every` (strain; 0 = off -> 0).
std::int64_t steps_per_interval(const engine::Parameters& p, double dt, double every);

}  // namespace densa::app
