#include "engine/block_average.hpp"

#include <algorithm>
#include <cmath>

namespace densa::engine {

BlockEstimate block_average(const std::vector<double>& x, int blocks) {
  BlockEstimate e;
  e.samples = static_cast<int>(x.size());
  if (x.empty()) return e;
  const int nb = std::max(1, std::min(blocks, e.samples));
  const std::size_t per = x.size() / static_cast<std::size_t>(nb);
  std::vector<double> means(static_cast<std::size_t>(nb), 0.0);
  // Use the last nb*per samples so every block has the same length.
  const std::size_t skip = x.size() - per * static_cast<std::size_t>(nb);
  for (int b = 0; b < nb; ++b) {
    double s = 0.0;
    for (std::size_t k = 0; k < per; ++k) s += x[skip + static_cast<std::size_t>(b) * per + k];
    means[static_cast<std::size_t>(b)] = s / static_cast<double>(per);
  }
  double m = 0.0;
  for (double v : means) m += v;
  m /= nb;
  double var = 0.0;
  for (double v : means) var += (v - m) * (v - m);
  e.mean = m;
  e.blocks = nb;
  e.err = nb > 1 ? std::sqrt(var / (nb - 1) / nb) : 0.0;
  return e;
}

}  // namespace densa::engine
