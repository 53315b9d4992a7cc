#include "engine/observables/steady_average.hpp"

#include <cmath>

namespace densa::engine {

SteadyAverage steady_average(const std::vector<double>& window, int min_blocks) {
  SteadyAverage a;
  std::vector<double> x;
  x.reserve(window.size());
  for (double v : window) {
    if (std::isnan(v))
      ++a.undefined;
    else
      x.push_back(v);
  }
  a.samples = static_cast<std::int64_t>(x.size());
  if (x.empty()) return a;
  double sum = 0.0;
  for (double v : x) sum += v;
  a.mean = sum / static_cast<double>(x.size());
  a.error = blocking_error(x, min_blocks);
  return a;
}

}  // namespace densa::engine
