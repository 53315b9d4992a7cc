// `densa analyze DIR`: post-processing from the particle frames a run wrote — the velocity
// correlation c(r) of the non-affine velocities and its length xi over a strain window,
// recomputed from particles_*.vtu (for runs made before a change of definition, or with another
// window or binning than the run's own analysis), and the non-affine mean-square displacement
// over the window and against the lag between frames.
#pragma once

#include <CLI/CLI.hpp>

namespace densa::app {

void register_analyze_command(CLI::App& app, int& exit_code);

}  // namespace densa::app
