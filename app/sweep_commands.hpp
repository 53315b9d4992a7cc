// Registers `densa sweep`, `densa sweep-task` and `densa collect` (docs/sweeps.md).
#pragma once

#include <CLI/CLI.hpp>

namespace densa::app {

void register_sweep_commands(CLI::App& app, int& exit_code);

}  // namespace densa::app
