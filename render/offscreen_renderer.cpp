#include "render/offscreen_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <fmt/core.h>
#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkOpenGLSphereMapper.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include "render/camera_placement.hpp"
#include "render/colormap.hpp"
#include "render/gl_binding_check.hpp"
#include "render/osmesa_context.hpp"
#include "render/overlay.hpp"
#include "render/slab.hpp"

namespace densa::render {
namespace {

// Spheres are drawn at this fraction of their radius: at full size they would hide the
// centre-to-centre chains running inside them.
constexpr double sphere_scale = 0.35;
constexpr Rgb8 passive_colour{190, 190, 190};
constexpr Rgb8 active_colour{40, 110, 200};

class ErrorFlag : public vtkCommand {
 public:
  static ErrorFlag* New() { return new ErrorFlag; }
  void Execute(vtkObject*, unsigned long, void* call_data) override {
    failed = true;
    if (message.empty() && call_data) message = static_cast<const char*>(call_data);
  }
  bool failed = false;
  std::string message;
};

}  // namespace

struct OffscreenRenderer::Impl {
  Impl(int width, int height);
  ~Impl();
  void draw(const ForceChainScene& scene, const RenderOptions& options);

  void update_chains(const ForceChainScene& scene, const RenderOptions& options, double length);
  void update_spheres(const ForceChainScene& scene, const RenderOptions& options, double length);
  void update_box(const ForceChainScene& scene);

  // The constructor's steps, in order.
  void attach_window(int width, int height);
  void set_up_chains();
  void set_up_spheres();
  void set_up_box();
  void set_up_readback();

  OsmesaContext context;  // first: destroyed last
  vtkNew<vtkCallbackCommand> make_current;
  vtkNew<vtkCallbackCommand> is_current;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;

  vtkNew<vtkLookupTable> lut;
  vtkNew<vtkPolyData> chain_data;
  vtkNew<vtkTubeFilter> tubes;
  vtkNew<vtkPolyDataMapper> chain_mapper;
  vtkNew<vtkActor> chain_actor;

  vtkNew<vtkPolyData> sphere_data;
  vtkNew<vtkOpenGLSphereMapper> sphere_mapper;
  vtkNew<vtkActor> sphere_actor;

  vtkNew<vtkPolyData> box_data;
  vtkNew<vtkPolyDataMapper> box_mapper;
  vtkNew<vtkActor> box_actor;

  Overlay overlay{renderer};  // the title and the colour bar

  vtkNew<vtkWindowToImageFilter> grab;
  vtkNew<vtkPNGWriter> png;
};

OffscreenRenderer::Impl::Impl(int width, int height) : context(width, height) {
  attach_window(width, height);
  set_up_chains();
  set_up_spheres();
  set_up_box();
  set_up_readback();
}

void OffscreenRenderer::Impl::attach_window(int width, int height) {
  // The window draws into the OSMesa context: VTK asks through these two events whether the
  // context is current and to make it so.
  make_current->SetClientData(&context);
  make_current->SetCallback([](vtkObject*, unsigned long, void* client, void*) {
    try {
      static_cast<OsmesaContext*>(client)->make_current();
    } catch (const std::exception&) {
      // VTK cannot take an exception here; the next draw() reports the failure.
    }
  });
  is_current->SetClientData(&context);
  is_current->SetCallback([](vtkObject*, unsigned long, void* client, void* call_data) {
    *static_cast<bool*>(call_data) = static_cast<OsmesaContext*>(client)->is_current();
  });
  window->AddObserver(vtkCommand::WindowMakeCurrentEvent, make_current);
  window->AddObserver(vtkCommand::WindowIsCurrentEvent, is_current);
  window->SetSize(width, height);
  window->SetMultiSamples(0);  // MSAA costs ~4x per frame on llvmpipe; FXAA instead
  window->AddRenderer(renderer);
  if (!window->InitializeFromCurrentContext()) {
    throw std::runtime_error(
        "VTK cannot use the OSMesa context (needs OpenGL 3.2; see "
        "docs/rendering.md)");
  }

  renderer->SetBackground(1.0, 1.0, 1.0);
  renderer->SetBackgroundAlpha(1.0);
  renderer->UseFXAAOn();
}

void OffscreenRenderer::Impl::set_up_chains() {
  // Force chains: flat (unlit) tubes coloured by |F_c| through a clamped lookup table.
  lut->SetNumberOfTableValues(colormap_size);
  lut->SetTableRange(0.0, 0.5);
  for (int k = 0; k < colormap_size; ++k) {
    const Rgb8 c = colormap_entry(k);
    lut->SetTableValue(k, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, 1.0);
  }
  lut->SetRampToLinear();
  lut->UseBelowRangeColorOff();
  lut->UseAboveRangeColorOff();  // out-of-range values clamp to the end colours
  tubes->SetInputData(chain_data);
  tubes->SetNumberOfSides(8);
  tubes->CappingOff();
  chain_mapper->SetInputConnection(tubes->GetOutputPort());
  chain_mapper->SetLookupTable(lut);
  chain_mapper->SetScalarModeToUseCellData();
  chain_mapper->SetColorModeToMapScalars();
  chain_mapper->ScalarVisibilityOn();
  chain_actor->SetMapper(chain_mapper);
  chain_actor->GetProperty()->LightingOff();
  renderer->AddActor(chain_actor);
}

void OffscreenRenderer::Impl::set_up_spheres() {
  // Spheres: impostors (a quad per vertex cell), radius from a float point array.
  sphere_mapper->SetInputData(sphere_data);
  sphere_mapper->SetScaleArray("radius");
  sphere_mapper->SetScalarModeToUsePointFieldData();
  sphere_mapper->SelectColorArray("colour");
  sphere_mapper->SetColorModeToDirectScalars();
  sphere_mapper->ScalarVisibilityOn();
  sphere_actor->SetMapper(sphere_mapper);
  sphere_actor->GetProperty()->SetAmbient(0.3);
  sphere_actor->GetProperty()->SetDiffuse(0.7);
  sphere_actor->GetProperty()->SetSpecular(0.1);
  renderer->AddActor(sphere_actor);
}

void OffscreenRenderer::Impl::set_up_box() {
  // The sheared cell: 12 black edges.
  box_mapper->SetInputData(box_data);
  box_mapper->ScalarVisibilityOff();
  box_actor->SetMapper(box_mapper);
  box_actor->GetProperty()->SetColor(0.0, 0.0, 0.0);
  box_actor->GetProperty()->LightingOff();
  box_actor->GetProperty()->SetLineWidth(2.0);
  renderer->AddActor(box_actor);
}

void OffscreenRenderer::Impl::set_up_readback() {
  // Read-back of what was just drawn (no second render), PNG with fast compression.
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  png->SetInputConnection(grab->GetOutputPort());
  png->SetCompressionLevel(1);
}

OffscreenRenderer::Impl::~Impl() {
  // GL resources go while the context is current; the context itself goes last (member order).
  try {
    context.make_current();
  } catch (const std::exception&) {
  }
  window->Finalize();
}

void OffscreenRenderer::Impl::update_chains(const ForceChainScene& scene,
                                            const RenderOptions& options, double length) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToFloat();
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkDoubleArray> force;
  force->SetName("force_magnitude");
  vtkNew<vtkFloatArray> radius;
  radius->SetName("radius");
  pts->Allocate(static_cast<vtkIdType>(2 * scene.segments.size()));
  for (const ChainSegment& s : scene.segments) {
    if (!in_slab(s, options.slab, length)) continue;
    const vtkIdType a = pts->InsertNextPoint(s.from.data());
    const vtkIdType b = pts->InsertNextPoint(s.to.data());
    const vtkIdType ids[2] = {a, b};
    lines->InsertNextCell(2, ids);
    force->InsertNextValue(s.force);
    if (options.scale_width) {
      // Radius from 0.3 to 1.5 x chain_radius as |F_c| goes from 0 to the cap.
      const double t = options.cap > 0.0 ? std::clamp(s.force / options.cap, 0.0, 1.0) : 1.0;
      const auto r = static_cast<float>(options.chain_radius * (0.3 + 1.2 * t));
      radius->InsertNextValue(r);
      radius->InsertNextValue(r);
    }
  }
  chain_data->Initialize();
  chain_data->SetPoints(pts);
  chain_data->SetLines(lines);
  chain_data->GetCellData()->SetScalars(force);
  if (options.scale_width) {
    chain_data->GetPointData()->SetScalars(radius);
    tubes->SetVaryRadiusToVaryRadiusByAbsoluteScalar();
  } else {
    tubes->SetVaryRadiusToVaryRadiusOff();
  }
  tubes->SetRadius(options.chain_radius);
  chain_mapper->SetScalarRange(0.0, options.cap);
  lut->SetTableRange(0.0, options.cap);
  chain_actor->SetVisibility(lines->GetNumberOfCells() > 0);
}

void OffscreenRenderer::Impl::update_spheres(const ForceChainScene& scene,
                                             const RenderOptions& options, double length) {
  sphere_data->Initialize();
  if (!options.particles || scene.spheres.empty()) {
    sphere_actor->SetVisibility(false);
    return;
  }
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToFloat();
  vtkNew<vtkCellArray> verts;
  vtkNew<vtkFloatArray> radius;  // must be float for vtkOpenGLSphereMapper
  radius->SetName("radius");
  vtkNew<vtkUnsignedCharArray> colour;
  colour->SetName("colour");
  colour->SetNumberOfComponents(3);
  for (const SphereGlyph& g : scene.spheres) {
    if (!in_slab(g.centre[2], options.slab, length)) continue;
    const vtkIdType id = pts->InsertNextPoint(g.centre.data());
    verts->InsertNextCell(1, &id);
    radius->InsertNextValue(static_cast<float>(sphere_scale * g.radius));
    colour->InsertNextTypedTuple((g.active ? active_colour : passive_colour).data());
  }
  sphere_data->SetPoints(pts);
  sphere_data->SetVerts(verts);
  sphere_data->GetPointData()->AddArray(radius);
  sphere_data->GetPointData()->AddArray(colour);
  sphere_actor->SetVisibility(verts->GetNumberOfCells() > 0);
}

void OffscreenRenderer::Impl::update_box(const ForceChainScene& scene) {
  box_data->Initialize();
  if (!(scene.box_length > 0.0)) {
    box_actor->SetVisibility(false);
    return;
  }
  const double l = scene.box_length;
  vtkNew<vtkPoints> pts;
  for (int k = 0; k < 8; ++k) {  // corner k = (x, y, z) bits, top face shifted by the offset
    const double x = (k & 1) ? l : 0.0, y = (k & 2) ? l : 0.0, z = (k & 4) ? l : 0.0;
    pts->InsertNextPoint(x + scene.box_offset * y / l, y, z);
  }
  vtkNew<vtkCellArray> edges;
  for (int a = 0; a < 8; ++a) {
    for (int bit : {1, 2, 4}) {
      if (a & bit) continue;
      const vtkIdType ids[2] = {a, a | bit};
      edges->InsertNextCell(2, ids);
    }
  }
  box_data->SetPoints(pts);
  box_data->SetLines(edges);
  box_actor->SetVisibility(true);
}

void OffscreenRenderer::Impl::draw(const ForceChainScene& scene, const RenderOptions& options) {
  if (options.width <= 0 || options.height <= 0) {
    throw std::runtime_error(fmt::format("bad image size {}x{}", options.width, options.height));
  }
  if (options.width != context.width() || options.height != context.height()) {
    context.resize(options.width, options.height);
    window->SetSize(options.width, options.height);
  }
  context.make_current();
  const double length = scene_length(scene);
  update_chains(scene, options, length);
  update_spheres(scene, options, length);
  update_box(scene);
  overlay.update(scene, options, context.height());
  place_camera(*renderer, scene, options, length,
               static_cast<double>(context.width()) / context.height());
  window->Render();
  grab->Modified();
  grab->Update();
}

OffscreenRenderer::OffscreenRenderer(int width, int height) {
  check_gl_binding();
  impl_ = std::make_unique<Impl>(width, height);
}

OffscreenRenderer::~OffscreenRenderer() = default;

RgbImage OffscreenRenderer::render(const ForceChainScene& scene, const RenderOptions& options) {
  impl_->draw(scene, options);
  vtkImageData* image = impl_->grab->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  auto* scalars = vtkUnsignedCharArray::SafeDownCast(image->GetPointData()->GetScalars());
  if (!scalars || scalars->GetNumberOfComponents() != 3) {
    throw std::runtime_error("could not read the picture back");
  }
  RgbImage out;
  out.width = dims[0];
  out.height = dims[1];
  const std::size_t row = static_cast<std::size_t>(out.width) * 3;
  out.rgb.resize(row * static_cast<std::size_t>(out.height));
  const unsigned char* src = scalars->GetPointer(0);
  for (int y = 0; y < out.height; ++y) {  // VTK's rows start at the bottom
    std::copy_n(src + static_cast<std::size_t>(out.height - 1 - y) * row, row,
                out.rgb.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y) * row));
  }
  return out;
}

void OffscreenRenderer::render_png(const ForceChainScene& scene, const RenderOptions& options,
                                   const std::string& png_path) {
  const std::filesystem::path parent = std::filesystem::path(png_path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
    throw std::runtime_error("cannot write " + png_path + ": no directory " + parent.string());
  }
  impl_->draw(scene, options);
  vtkNew<ErrorFlag> errors;
  const unsigned long tag = impl_->png->AddObserver(vtkCommand::ErrorEvent, errors);
  impl_->png->SetFileName(png_path.c_str());
  impl_->png->Write();
  impl_->png->RemoveObserver(tag);
  if (errors->failed || impl_->png->GetErrorCode() != 0) {
    throw std::runtime_error("cannot write " + png_path);
  }
}

std::array<double, 2> OffscreenRenderer::world_to_pixel(const io::Vec3d& p) const {
  vtkRenderer* r = impl_->renderer;
  r->SetWorldPoint(p[0], p[1], p[2], 1.0);
  r->WorldToDisplay();
  double d[3];
  r->GetDisplayPoint(d);
  return {d[0], impl_->context.height() - d[1]};
}

}  // namespace densa::render
