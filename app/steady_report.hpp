// The console's account of a run's steady state at its end, from summary.json's `steady` and
// `warnings` (docs/model.md "Steady-state statistics"): each quantity's mean +- err, "n/a" where
// there is no data, and whether its blocking error reached a plateau.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

namespace densa::app {

// A console line of numbers with the undefined ones (NaN, "nan" as fmt writes it) shown as
// "n/a" in the same width.
std::string mark_undefined(std::string line);

void print_steady_state(std::ostream& log, const nlohmann::json& summary);

}  // namespace densa::app
