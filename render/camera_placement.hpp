// Where the renderer's camera looks from: the xy view (parallel projection, the sheared cell
// fitted beside the title and the colour bar) or the oblique perspective view.
#pragma once

#include "render/render_options.hpp"
#include "render/scene.hpp"

class vtkRenderer;

namespace densa::render {

// Places `renderer`'s active camera on the scene of length scale `length` (render/slab.hpp's
// scene_length) for a picture of width / height `aspect`, and sets its clipping range.
void place_camera(vtkRenderer& renderer, const ForceChainScene& scene, const RenderOptions& options,
                  double length, double aspect);

}  // namespace densa::render
