// The grid of a sweep file (app/sweep_spec.hpp): its axes, one per key of [sweep.grid] and one
// per [[sweep.zip]] table (whose keys vary together), in file order; and their Cartesian product,
// the state points, the last axis varying fastest.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "app/sweep_spec.hpp"
#include "app/sweep_toml.hpp"

namespace densa::app::sweep_file {

// Values of the sweep file that are overrides of one run's config, with where they came from.
using Assignment = std::vector<SweepValue>;

// One state point: the values it gives the varied keys, and where its runs start from.
struct StatePoint {
  Assignment values;
  std::filesystem::path from;  // empty: a fresh packing
  int from_line = 0;
};

// The keys the grid, the zips and the points vary, in file order, with the first line that
// varies each.
struct VariedKeys {
  std::vector<std::string> keys;
  std::map<std::string, int> line;
  void note(const std::string& key, int l) {
    if (line.emplace(key, l).second) keys.push_back(key);
  }
  bool contains(const std::string& key) const { return line.count(key) > 0; }
};

// The axes of [sweep.grid] and [[sweep.zip]]; the keys they vary are noted in `varied`.
std::vector<std::vector<Assignment>> grid_axes(const toml::table& sweep, const std::string& file,
                                               VariedKeys& varied);

// The Cartesian product of `axes` (none: no state point); more than a million is refused.
std::vector<StatePoint> grid_points(const std::vector<std::vector<Assignment>>& axes,
                                    const std::string& file);

}  // namespace densa::app::sweep_file
