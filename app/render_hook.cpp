#include "app/render_hook.hpp"

#include <memory>

#include "app/analyze_command.hpp"
#include "app/bench_command.hpp"
#include "app/sweep_commands.hpp"

#include "render/offscreen_renderer.hpp"
#include "render/render_command.hpp"
#include "render/scene.hpp"

namespace densa::app {

// One offscreen renderer (one OSMesa context) per run, created at the first picture.
RenderHook render_hook() {
  auto renderer = std::make_shared<std::unique_ptr<render::OffscreenRenderer>>();
  return [renderer](const io::Frame& frame, const engine::Parameters& p,
                    const std::filesystem::path& png) {
    if (!*renderer) *renderer = std::make_unique<render::OffscreenRenderer>();
    render::ForceChainScene scene = render::scene_from_frame(frame);
    scene.label = render::parameter_label({p.system.phi, p.active.fraction, p.active.force,
                                           p.active.persistence, p.contact.friction});
    (*renderer)->render_png(scene, render::RenderOptions{}, png.string());
  };
}

void register_extra_commands(CLI::App& app, int& exit_code) {
  render::register_render_command(app, exit_code);
  register_bench_command(app, exit_code);
  register_analyze_command(app, exit_code);
  register_sweep_commands(app, exit_code);
}

}  // namespace densa::app
