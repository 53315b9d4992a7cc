#include "app/sweep_grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <utility>

#include "app/sweep_axis.hpp"
#include "engine/errors.hpp"

namespace densa::app::sweep_file {

namespace {

using Axis = std::vector<Assignment>;
// An axis with the node that places it in the file.
using PlacedAxis = std::pair<const toml::node*, Axis>;

// One axis per key of [sweep.grid].
void add_grid_axes(const toml::table& sweep, const std::string& file,
                   std::vector<PlacedAxis>& axes) {
  const toml::table* grid = table_at(sweep, "grid", file);
  if (!grid) return;
  const auto es = entries(*grid, file, "sweep.grid");
  if (es.empty())
    throw InputError(fmt::format("{}: empty grid: [sweep.grid] has no keys", at(file, *grid)));
  for (const auto& e : es) {
    Axis axis;
    for (auto& v : axis_values(e, file, "sweep.grid")) axis.push_back({v});
    axes.emplace_back(e.node, std::move(axis));
  }
}

// One axis per [[sweep.zip]] table: its keys' values side by side.
void add_zip_axes(const toml::table& sweep, const std::string& file,
                  std::vector<PlacedAxis>& axes) {
  for (const toml::table* zip : tables_at(sweep, "zip", file)) {
    const auto es = entries(*zip, file, "sweep.zip");
    if (es.empty())
      throw InputError(fmt::format("{}: empty grid: [[sweep.zip]] has no keys", at(file, *zip)));
    Axis axis;
    std::string first_key;
    for (const auto& e : es) {
      const auto values = axis_values(e, file, "sweep.zip");
      if (axis.empty()) {
        axis.resize(values.size());
        first_key = e.key;
      } else if (values.size() != axis.size()) {
        throw InputError(fmt::format(
            "{}: the zipped keys must have as many values each: '{}' has {}, '{}' has {}",
            at(file, *e.node), first_key, axis.size(), e.key, values.size()));
      }
      for (std::size_t k = 0; k < values.size(); ++k) axis[k].push_back(values[k]);
    }
    axes.emplace_back(es.front().node, std::move(axis));
  }
}

}  // namespace

std::vector<std::vector<Assignment>> grid_axes(const toml::table& sweep, const std::string& file,
                                               VariedKeys& varied) {
  std::vector<PlacedAxis> placed;
  add_grid_axes(sweep, file, placed);
  add_zip_axes(sweep, file, placed);
  std::stable_sort(placed.begin(), placed.end(),
                   [](const auto& a, const auto& b) { return before(a.first, b.first); });
  std::vector<Axis> axes;
  for (auto& [node, axis] : placed) {
    for (const auto& v : axis.front()) varied.note(v.key, v.line);
    axes.push_back(std::move(axis));
  }
  return axes;
}

std::vector<StatePoint> grid_points(const std::vector<std::vector<Assignment>>& axes,
                                    const std::string& file) {
  std::vector<StatePoint> points;
  if (axes.empty()) return points;
  std::vector<std::size_t> idx(axes.size(), 0);
  while (true) {
    StatePoint p;
    for (std::size_t a = 0; a < axes.size(); ++a)
      for (const auto& v : axes[a][idx[a]]) p.values.push_back(v);
    points.push_back(std::move(p));
    std::size_t a = axes.size();
    while (a > 0 && ++idx[a - 1] == axes[a - 1].size()) idx[--a] = 0;
    if (a == 0) break;
    if (points.size() > 1'000'000)
      throw InputError(fmt::format("{}: the grid has more than a million state points", file));
  }
  return points;
}

}  // namespace densa::app::sweep_file
