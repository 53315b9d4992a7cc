// How a force-chain picture is drawn: size, colour cap, camera, slab, what is shown.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace densa::render {

struct RenderOptions {
  enum class View {
    xy,   // flow–gradient plane seen down −z, parallel projection (the paper's figures)
    iso,  // oblique perspective view of the whole cell
  };

  int width = 1600;  // pixels
  int height = 1200;
  double cap = 0.5;  // |F_c| mapped to the top of the colour scale; larger forces get its colour
  View view = View::xy;
  double slab = 0.0;           // > 0: only contacts whose midpoint z is within slab/2 of L/2
  bool particles = false;      // draw the spheres (reduced radius) as well
  bool scale_width = false;    // chain radius grows with the force
  double chain_radius = 0.15;  // tube radius in simulation length units (a_s = 1)
  std::string title;           // empty: the scene's parameter line and its strain
};

// "xy" or "iso"; nothing for anything else.
std::optional<RenderOptions::View> parse_view(std::string_view name);

}  // namespace densa::render
