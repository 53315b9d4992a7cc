#include "render/render_options.hpp"

namespace densa::render {

std::optional<RenderOptions::View> parse_view(std::string_view name) {
  if (name == "xy") return RenderOptions::View::xy;
  if (name == "iso") return RenderOptions::View::iso;
  return std::nullopt;
}

}  // namespace densa::render
