// Steady-state mean of one thermo column over the steady window (docs/model.md "Steady-state
// statistics"): the mean of every defined sample in the window, with its standard error from
// Flyvbjerg–Petersen blocking (engine/observables/blocking_error.hpp). Undefined samples (NaN, e.g.
// a ratio over a zero pressure) are left out and counted.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "engine/observables/blocking_error.hpp"

namespace densa::engine {

struct SteadyAverage {
  std::optional<double> mean;  // none without a defined sample
  BlockingError error;
  std::int64_t samples = 0;    // defined samples, all of them in the mean
  std::int64_t undefined = 0;  // NaN samples left out
};

SteadyAverage steady_average(const std::vector<double>& window, int min_blocks);

}  // namespace densa::engine
