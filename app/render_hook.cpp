#include "app/render_hook.hpp"

namespace densa::app {

RenderHook render_hook() { return {}; }
void register_extra_commands(CLI::App&, int&) {}

}  // namespace densa::app
