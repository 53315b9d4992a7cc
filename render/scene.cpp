#include "render/scene.hpp"

#include <cmath>

#include <fmt/core.h>

#include "io/contact_segments.hpp"

namespace densa::render {

std::string parameter_label(const TitleParameters& p) {
  std::string label;
  auto add = [&label](const char* symbol, const std::optional<double>& v) {
    if (!v) return;
    if (!label.empty()) label += "   ";
    label += fmt::format("{} = {:g}", symbol, *v);
  };
  add("φ", p.phi);
  add("C_a", p.active_fraction);
  add("F_a", p.active_force);
  add("τ_p", p.persistence);
  add("μ_p", p.friction);
  return label;
}

ForceChainScene scene_from_frame(const io::Frame& frame) {
  ForceChainScene scene;
  scene.box_length = frame.box.length;
  scene.box_offset = frame.box.offset;
  scene.strain = frame.strain;

  const io::ContactFrame& contacts = frame.contacts;
  const auto segments = io::contact_segments(contacts, /*include_lubrication=*/false);
  scene.segments.reserve(segments.size());
  for (const io::Segment& s : segments) {
    const io::Vec3d& f = contacts.force[s.contact];
    scene.segments.push_back({s.from, s.to, std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2])});
  }

  const io::ParticleFrame& p = frame.particles;
  scene.spheres.reserve(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    SphereGlyph g;
    g.centre = p.position[k];
    if (k < p.radius.size()) g.radius = p.radius[k];
    g.active = k < p.active.size() && p.active[k] != 0;
    scene.spheres.push_back(g);
  }
  return scene;
}

}  // namespace densa::render
