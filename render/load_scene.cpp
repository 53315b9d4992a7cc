#include "render/load_scene.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <tuple>
#include <utility>

#include <fmt/core.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <nlohmann/json.hpp>

#include "engine/errors.hpp"
#include "io/pvd_collection.hpp"
#include "io/vtu_reader.hpp"

namespace fs = std::filesystem;

namespace densa::render {
namespace {

using io::field_value;
using io::read_vtu;

// contacts_000003.vtu -> <kind>_000003.vtu next to it; nothing for other names.
std::optional<fs::path> sibling(const fs::path& contacts_vtu, const std::string& kind) {
  const std::string name = contacts_vtu.filename().string();
  const std::string prefix = "contacts";
  if (name.rfind(prefix, 0) != 0) return std::nullopt;
  fs::path p = contacts_vtu.parent_path() / (kind + name.substr(prefix.size()));
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return std::nullopt;
  return p;
}

// The cell from a box_*.vtu hexahedron: L from the y extent, offset = mean x of the top
// corners minus mean x of the bottom ones.
std::optional<std::pair<double, double>> box_from_file(const fs::path& box_vtu) {
  auto grid = read_vtu(box_vtu);
  vtkPoints* pts = grid->GetPoints();
  if (!pts || pts->GetNumberOfPoints() < 8) return std::nullopt;
  double bounds[6];
  pts->GetBounds(bounds);
  const double length = bounds[3] - bounds[2];
  if (!(length > 0.0)) return std::nullopt;
  double top = 0.0, bottom = 0.0;
  int n_top = 0, n_bottom = 0;
  for (vtkIdType k = 0; k < pts->GetNumberOfPoints(); ++k) {
    double p[3];
    pts->GetPoint(k, p);
    if (std::abs(p[1] - bounds[3]) < 1e-9 * length) {
      top += p[0];
      ++n_top;
    } else if (std::abs(p[1] - bounds[2]) < 1e-9 * length) {
      bottom += p[0];
      ++n_bottom;
    }
  }
  if (n_top == 0 || n_bottom == 0) return std::nullopt;
  return std::pair{length, top / n_top - bottom / n_bottom};
}

void read_spheres(const fs::path& particles_vtu, ForceChainScene& scene) {
  auto grid = read_vtu(particles_vtu);
  vtkPoints* pts = grid->GetPoints();
  if (!pts) return;
  vtkPointData* pd = grid->GetPointData();
  vtkDataArray* radius = pd->GetArray("radius");
  vtkDataArray* diameter = pd->GetArray("diameter");
  vtkDataArray* active = pd->GetArray("active");
  const vtkIdType n = pts->GetNumberOfPoints();
  scene.spheres.reserve(static_cast<std::size_t>(n));
  for (vtkIdType k = 0; k < n; ++k) {
    SphereGlyph g;
    pts->GetPoint(k, g.centre.data());
    if (radius && radius->GetNumberOfTuples() == n) {
      g.radius = radius->GetComponent(k, 0);
    } else if (diameter && diameter->GetNumberOfTuples() == n) {
      g.radius = 0.5 * diameter->GetComponent(k, 0);
    }
    g.active = active && active->GetNumberOfTuples() == n && active->GetComponent(k, 0) != 0.0;
    scene.spheres.push_back(g);
  }
}

}  // namespace

std::vector<SceneFrame> list_scene_frames(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw InputError("cannot read " + path.string() + ": no such file or directory");
  fs::path pvd = path;
  if (fs::is_directory(path, ec)) {
    pvd = path / "contacts.pvd";
    if (!fs::exists(pvd, ec)) {
      throw InputError(path.string() + ": no contacts.pvd (not a densa output directory?)");
    }
  } else if (path.extension() == ".vtu") {
    auto grid = read_vtu(path);
    return {SceneFrame{field_value(*grid, "TimeValue").value_or(0.0), path}};
  } else if (path.extension() != ".pvd") {
    throw InputError(path.string() + ": expected a run directory, a .pvd or a .vtu file");
  }
  const io::PvdCollection collection = io::PvdCollection::load(pvd);
  if (collection.entries().empty())
    throw InputError(pvd.string() + ": the collection has no frames");
  std::vector<SceneFrame> frames;
  frames.reserve(collection.entries().size());
  for (const io::PvdEntry& e : collection.entries()) {
    frames.push_back({e.timestep, pvd.parent_path() / e.file});
  }
  return frames;
}

SceneFrame select_frame(const std::vector<SceneFrame>& frames, const FrameSelection& selection,
                        const std::string& source) {
  if (frames.empty()) throw InputError(source + ": no frames");
  if (selection.index) {
    if (*selection.index >= frames.size()) {
      throw InputError(fmt::format("{}: no frame {} (there are {}: 0..{})", source,
                                   *selection.index, frames.size(), frames.size() - 1));
    }
    return frames[*selection.index];
  }
  if (selection.strain) {
    const double s = *selection.strain;
    const auto [lo, hi] = std::minmax_element(
        frames.begin(), frames.end(),
        [](const SceneFrame& a, const SceneFrame& b) { return a.strain < b.strain; });
    const double spacing = frames.size() > 1
                               ? (hi->strain - lo->strain) / static_cast<double>(frames.size() - 1)
                               : 0.0;
    const double tolerance = std::max(0.5 * spacing, 1e-6 * (1.0 + std::abs(s)));
    if (!std::isfinite(s) || s < lo->strain - tolerance || s > hi->strain + tolerance) {
      throw InputError(fmt::format("{}: no frame at strain {} (frames span {}..{})", source, s,
                                   lo->strain, hi->strain));
    }
    return *std::min_element(frames.begin(), frames.end(),
                             [s](const SceneFrame& a, const SceneFrame& b) {
                               return std::abs(a.strain - s) < std::abs(b.strain - s);
                             });
  }
  return frames.back();
}

ForceChainScene load_scene_file(const fs::path& contacts_vtu, bool with_particles) {
  auto grid = read_vtu(contacts_vtu);
  ForceChainScene scene;
  scene.strain = field_value(*grid, "TimeValue").value_or(0.0);

  vtkCellData* cd = grid->GetCellData();
  vtkDataArray* magnitude = cd->GetArray("force_magnitude");
  vtkDataArray* force = cd->GetArray("force");
  vtkDataArray* lubrication = cd->GetArray("lubrication_only");
  const vtkIdType n_cells = grid->GetNumberOfCells();
  if (magnitude && magnitude->GetNumberOfTuples() != n_cells) magnitude = nullptr;
  if (force && (force->GetNumberOfTuples() != n_cells || force->GetNumberOfComponents() != 3)) {
    force = nullptr;
  }
  if (lubrication && lubrication->GetNumberOfTuples() != n_cells) lubrication = nullptr;

  vtkPoints* pts = grid->GetPoints();
  if (pts && !pts->GetData()) pts = nullptr;
  const vtkIdType n_points = pts ? pts->GetNumberOfPoints() : 0;
  // A contacts file holds line cells only (none when nothing touches). Any other file, such
  // as a particles_*.vtu (vertices) or a box_*.vtu (a hexahedron), has nothing to draw.
  vtkIdType lines = 0, vertices = 0;
  for (vtkIdType c = 0; c < n_cells; ++c) {
    const int type = grid->GetCellType(c);
    lines += type == VTK_LINE || type == VTK_POLY_LINE;
    vertices += type == VTK_VERTEX || type == VTK_POLY_VERTEX;
  }
  if (n_cells > 0 && lines == 0) {
    throw InputError(fmt::format(
        "{}: not a contacts file: its {} cells are {}, not the contact segments densa render "
        "draws; give a contacts_NNNNNN.vtu, a contacts.pvd or the run directory (--particles "
        "adds the particles of the particles_NNNNNN.vtu beside it)",
        contacts_vtu.string(), n_cells, vertices == n_cells ? "particles (vertices)" : "no lines"));
  }
  vtkNew<vtkIdList> ids;
  scene.segments.reserve(static_cast<std::size_t>(n_cells));
  for (vtkIdType c = 0; c < n_cells && pts; ++c) {
    const int type = grid->GetCellType(c);
    if (type != VTK_LINE && type != VTK_POLY_LINE) continue;
    if (lubrication && lubrication->GetComponent(c, 0) != 0.0) continue;
    double f = 0.0;
    if (magnitude) {
      f = magnitude->GetComponent(c, 0);
    } else if (force) {
      double v[3];
      force->GetTuple(c, v);
      f = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    }
    grid->GetCellPoints(c, ids);
    for (vtkIdType k = 0; k + 1 < ids->GetNumberOfIds(); ++k) {
      const vtkIdType a = ids->GetId(k), b = ids->GetId(k + 1);
      // A cell naming a point the file does not have (a damaged or crafted file): skipped.
      if (a < 0 || b < 0 || a >= n_points || b >= n_points) continue;
      ChainSegment s;
      pts->GetPoint(a, s.from.data());
      pts->GetPoint(b, s.to.data());
      s.force = f;
      scene.segments.push_back(s);
    }
  }

  if (auto length = field_value(*grid, "BoxLength"); length && *length > 0.0) {
    scene.box_length = *length;
    scene.box_offset = field_value(*grid, "BoxOffset").value_or(0.0);
  } else if (auto box_file = sibling(contacts_vtu, "box"); box_file) {
    if (auto box = box_from_file(*box_file)) std::tie(scene.box_length, scene.box_offset) = *box;
  }
  if (!(scene.box_length > 0.0) && pts && pts->GetNumberOfPoints() > 0) {
    double b[6];
    pts->GetBounds(b);
    scene.box_length = std::max({b[1] - b[0], b[3] - b[2], b[5] - b[4], 1.0});
  }

  if (with_particles) {
    if (auto particles = sibling(contacts_vtu, "particles")) read_spheres(*particles, scene);
  }
  scene.label = summary_label(contacts_vtu.parent_path() / "summary.json");
  return scene;
}

ForceChainScene load_scene(const fs::path& path, const FrameSelection& selection,
                           bool with_particles) {
  const auto frames = list_scene_frames(path);
  return load_scene_file(select_frame(frames, selection, path.string()).contacts_file,
                         with_particles);
}

std::string summary_label(const fs::path& summary_json) {
  try {
    std::ifstream in(summary_json);
    if (!in) return {};
    const auto summary = nlohmann::json::parse(in);
    const auto& config = summary.at("config");
    auto number = [&config](const char* section, const char* key) -> std::optional<double> {
      const auto sec = config.find(section);
      if (sec == config.end() || !sec->is_object()) return std::nullopt;
      const auto value = sec->find(key);
      if (value == sec->end() || !value->is_number()) return std::nullopt;
      return value->get<double>();
    };
    TitleParameters p;
    p.phi = number("system", "phi");
    p.active_fraction = number("active", "fraction");
    p.active_force = number("active", "force");
    p.persistence = number("active", "persistence");
    p.friction = number("contact", "friction");
    return parameter_label(p);
  } catch (const std::exception&) {
    return {};
  }
}

}  // namespace densa::render
