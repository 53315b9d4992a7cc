// Glue between the run loop and the render module: the in-run force-chain renderer and the
// extra subcommands (`densa render`, `densa bench`).
#pragma once

#include <CLI/CLI.hpp>

#include "app/run_loop.hpp"

namespace densa::app {

RenderHook render_hook();
void register_extra_commands(CLI::App& app, int& exit_code);

}  // namespace densa::app
