#include "render/camera_placement.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <vtkCamera.h>
#include <vtkRenderer.h>

namespace densa::render {

void place_camera(vtkRenderer& renderer, const ForceChainScene& scene, const RenderOptions& options,
                  double length, double aspect) {
  const double offset = scene.box_length > 0.0 ? scene.box_offset : 0.0;
  const double x_min = std::min(0.0, offset), x_max = length + std::max(0.0, offset);
  vtkCamera* camera = renderer.GetActiveCamera();
  camera->SetViewUp(0.0, 1.0, 0.0);
  if (options.view == RenderOptions::View::xy) {
    // The cell fills [0.04, 0.84] x [0.05, 0.90] of the picture at most, leaving room for the
    // title above and the colour bar on the right.
    constexpr double fit_x = 0.80, fit_y = 0.85, centre_x = 0.44, centre_y = 0.475;
    const double wx = x_max - x_min, wy = length;
    const double s = std::max(wx / (fit_x * 2.0 * aspect), wy / (fit_y * 2.0));
    const double fx = 0.5 * (x_min + x_max) + (0.5 - centre_x) * 2.0 * s * aspect;
    const double fy = 0.5 * length + (0.5 - centre_y) * 2.0 * s;
    camera->ParallelProjectionOn();
    camera->SetParallelScale(s);
    camera->SetFocalPoint(fx, fy, 0.5 * length);
    camera->SetPosition(fx, fy, 0.5 * length + 4.0 * length);
    camera->SetWindowCenter(0.0, 0.0);
  } else {
    // Oblique perspective: from the front-right-top, the whole cell inside the view cone.
    constexpr double view_angle = 30.0;
    const double c[3] = {0.5 * (x_min + x_max), 0.5 * length, 0.5 * length};
    const double d[3] = {0.55, 0.45, 0.70};
    const double dn = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double half_diagonal =
        0.5 * std::sqrt((x_max - x_min) * (x_max - x_min) + 2.0 * length * length);
    const double distance = half_diagonal / std::sin(0.5 * view_angle * std::numbers::pi / 180.0);
    camera->ParallelProjectionOff();
    camera->SetViewAngle(view_angle);
    camera->SetFocalPoint(c);
    camera->SetPosition(c[0] + distance * d[0] / dn, c[1] + distance * d[1] / dn,
                        c[2] + distance * d[2] / dn);
    camera->SetWindowCenter(0.12, 0.0);  // shift the cell left of the colour bar
  }
  camera->OrthogonalizeViewUp();
  renderer.ResetCameraClippingRange(x_min - length, x_max + length, -length, 2.0 * length, -length,
                                    2.0 * length);
}

}  // namespace densa::render
