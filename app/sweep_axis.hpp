// One axis of a sweep's grid (app/sweep_spec.hpp): the values a key takes, given as an array
// ("system.phi" = [0.53, 0.56]) or as a range, evenly spaced by a step
// ({ from = 0.5, to = 0.6, step = 0.01 }) or by a number of values, linearly or logarithmically
// ({ from = 0.1, to = 10.0, num = 5, log = true }). Errors name the key, the file and the line.
#pragma once

#include <string>
#include <vector>

#include "app/sweep_spec.hpp"
#include "app/sweep_toml.hpp"

namespace densa::app::sweep_file {

// The values of a range table { from, to, step } or { from, to, num, log } of config key `key`.
std::vector<SweepValue> range_values(const std::string& key, const toml::table& r,
                                     const std::string& file);

// The values of one axis of the grid (an array of values or a range table) in table
// `table_name` ("sweep.grid", "sweep.zip").
std::vector<SweepValue> axis_values(const Entry& e, const std::string& file,
                                    const std::string& table_name);

}  // namespace densa::app::sweep_file
