#include "render/overlay.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include <fmt/core.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCoordinate.h>
#include <vtkPoints.h>
#include <vtkProperty2D.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include "render/colormap.hpp"

namespace densa::render {
namespace {

// Layout of the overlay, in normalized viewport coordinates.
constexpr double bar_x0 = 0.885, bar_x1 = 0.915, bar_y0 = 0.20, bar_y1 = 0.80;
constexpr int bar_labels = 6;  // 0, cap/5, ..., cap

// A font with Greek letters and "≥" (VTK's built-in Arial has neither).
std::string find_unicode_font() {
  for (const char* f :
       {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/TTF/DejaVuSans.ttf",
        "/usr/share/fonts/dejavu/DejaVuSans.ttf"}) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(f, ec)) return f;
  }
  return {};
}

// ASCII stand-ins for the symbols we use, when no Unicode font is available.
std::string ascii_fallback(std::string s) {
  const std::pair<const char*, const char*> map[] = {
      {"φ", "phi"}, {"τ", "tau"}, {"μ", "mu"}, {"γ", "strain"}, {"≥", ">="}};
  for (const auto& [from, to] : map) {
    const std::string f = from;
    for (auto pos = s.find(f); pos != std::string::npos; pos = s.find(f, pos)) {
      s.replace(pos, f.size(), to);
    }
  }
  return s;
}

}  // namespace

Overlay::Overlay(vtkRenderer* renderer) : font_file_(find_unicode_font()) {
  // Colour bar: 256 quads in normalized viewport coordinates, a frame, labels, a title.
  vtkNew<vtkCoordinate> normalized;
  normalized->SetCoordinateSystemToNormalizedViewport();
  {
    vtkNew<vtkPoints> pts;
    vtkNew<vtkCellArray> quads;
    vtkNew<vtkUnsignedCharArray> colours;
    colours->SetNumberOfComponents(3);
    for (int k = 0; k <= colormap_size; ++k) {
      const double y = bar_y0 + (bar_y1 - bar_y0) * k / colormap_size;
      pts->InsertNextPoint(bar_x0, y, 0.0);
      pts->InsertNextPoint(bar_x1, y, 0.0);
    }
    for (vtkIdType k = 0; k < colormap_size; ++k) {
      const vtkIdType q[4] = {2 * k, 2 * k + 1, 2 * k + 3, 2 * k + 2};
      quads->InsertNextCell(4, q);
      const Rgb8 c = colormap_entry(static_cast<int>(k));
      colours->InsertNextTypedTuple(c.data());
    }
    bar_data_->SetPoints(pts);
    bar_data_->SetPolys(quads);
    bar_data_->GetCellData()->SetScalars(colours);
  }
  bar_mapper_->SetInputData(bar_data_);
  bar_mapper_->SetTransformCoordinate(normalized);
  bar_mapper_->SetScalarModeToUseCellData();
  bar_mapper_->SetColorModeToDirectScalars();
  bar_actor_->SetMapper(bar_mapper_);
  renderer->AddActor2D(bar_actor_);
  {
    vtkNew<vtkPoints> pts;
    pts->InsertNextPoint(bar_x0, bar_y0, 0.0);
    pts->InsertNextPoint(bar_x1, bar_y0, 0.0);
    pts->InsertNextPoint(bar_x1, bar_y1, 0.0);
    pts->InsertNextPoint(bar_x0, bar_y1, 0.0);
    vtkNew<vtkCellArray> loop;
    const vtkIdType ids[5] = {0, 1, 2, 3, 0};
    loop->InsertNextCell(5, ids);
    bar_frame_data_->SetPoints(pts);
    bar_frame_data_->SetLines(loop);
  }
  bar_frame_mapper_->SetInputData(bar_frame_data_);
  bar_frame_mapper_->SetTransformCoordinate(normalized);
  bar_frame_actor_->SetMapper(bar_frame_mapper_);
  bar_frame_actor_->GetProperty()->SetColor(0.0, 0.0, 0.0);
  bar_frame_actor_->GetProperty()->SetLineWidth(1.5);
  renderer->AddActor2D(bar_frame_actor_);
  for (int k = 0; k < bar_labels; ++k) {
    auto label = vtkSmartPointer<vtkTextActor>::New();
    label->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    label->SetPosition(bar_x1 + 0.008, bar_y0 + (bar_y1 - bar_y0) * k / (bar_labels - 1));
    renderer->AddActor2D(label);
    bar_label_.push_back(label);
  }
  bar_title_->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  bar_title_->SetPosition(0.5 * (bar_x0 + bar_x1), bar_y1 + 0.03);
  renderer->AddActor2D(bar_title_);
  title_->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  title_->SetPosition(0.02, 0.975);
  renderer->AddActor2D(title_);
}

std::string Overlay::text(std::string s) const {
  return font_file_.empty() ? ascii_fallback(std::move(s)) : s;
}

void Overlay::style_text(vtkTextProperty* p, double size) const {
  p->SetColor(0.0, 0.0, 0.0);
  p->SetFontSize(std::max(8, static_cast<int>(std::lround(size))));
  if (!font_file_.empty()) {
    p->SetFontFamily(VTK_FONT_FILE);
    p->SetFontFile(font_file_.c_str());
  } else {
    p->SetFontFamilyToArial();
  }
}

void Overlay::update(const ForceChainScene& scene, const RenderOptions& options, int height) {
  const double scale = height / 1200.0;

  std::string line = options.title;
  if (line.empty()) {
    line = scene.label;
    if (!line.empty()) line += "   ";
    line += fmt::format("γ = {:.4g}", scene.strain);
  }
  title_->SetInput(text(line).c_str());
  style_text(title_->GetTextProperty(), 30.0 * scale);
  title_->GetTextProperty()->SetJustificationToLeft();
  title_->GetTextProperty()->SetVerticalJustificationToTop();

  for (int k = 0; k < bar_labels; ++k) {
    const double value = options.cap * k / (bar_labels - 1);
    const std::string s =
        k + 1 == bar_labels ? fmt::format("≥ {:g}", value) : fmt::format("{:g}", value);
    bar_label_[static_cast<std::size_t>(k)]->SetInput(text(s).c_str());
    vtkTextProperty* p = bar_label_[static_cast<std::size_t>(k)]->GetTextProperty();
    style_text(p, 24.0 * scale);
    p->SetJustificationToLeft();
    p->SetVerticalJustificationToCentered();
  }
  bar_title_->SetInput("|F_c|");
  style_text(bar_title_->GetTextProperty(), 26.0 * scale);
  bar_title_->GetTextProperty()->SetJustificationToCentered();
  bar_title_->GetTextProperty()->SetVerticalJustificationToBottom();
}

}  // namespace densa::render
