// The 2D overlay of a force-chain picture (docs/rendering.md): the title line (the run's label
// and strain, or the caller's title) and the colour bar on the right — the colormap as quads,
// a frame, labels 0, cap/5, ..., "≥ cap" and "|F_c|". Text uses a Unicode font when one is
// installed (DejaVu Sans) and ASCII stand-ins for φ, τ, μ, γ, ≥ otherwise.
#pragma once

#include <string>
#include <vector>

#include <vtkActor2D.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>

#include "render/render_options.hpp"
#include "render/scene.hpp"

class vtkTextProperty;

namespace densa::render {

class Overlay {
 public:
  // Builds the actors and adds them to `renderer` (which must outlive the overlay).
  explicit Overlay(vtkRenderer* renderer);
  // Texts and sizes for this picture, `height` pixels tall.
  void update(const ForceChainScene& scene, const RenderOptions& options, int height);

 private:
  void style_text(vtkTextProperty* p, double size) const;
  std::string text(std::string s) const;

  std::string font_file_;
  vtkNew<vtkTextActor> title_;
  vtkNew<vtkPolyData> bar_data_;
  vtkNew<vtkPolyDataMapper2D> bar_mapper_;
  vtkNew<vtkActor2D> bar_actor_;
  vtkNew<vtkPolyData> bar_frame_data_;
  vtkNew<vtkPolyDataMapper2D> bar_frame_mapper_;
  vtkNew<vtkActor2D> bar_frame_actor_;
  vtkNew<vtkTextActor> bar_title_;
  std::vector<vtkSmartPointer<vtkTextActor>> bar_label_;
};

}  // namespace densa::render
