#include "app/render_hook.hpp"

#include "app/bench_command.hpp"

namespace densa::app {

RenderHook render_hook() { return {}; }
void register_extra_commands(CLI::App& app, int& exit_code) {
  register_bench_command(app, exit_code);
}

}  // namespace densa::app
