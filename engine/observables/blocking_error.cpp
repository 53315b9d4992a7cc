#include "engine/observables/blocking_error.hpp"

#include <cmath>

namespace densa::engine {

std::int64_t BlockingError::blocks() const {
  return level ? levels[static_cast<std::size_t>(*level)].blocks : 0;
}

namespace {
BlockingLevel level_error(const std::vector<double>& b, int level) {
  const auto m = static_cast<double>(b.size());
  double mean = 0.0;
  for (double v : b) mean += v;
  mean /= m;
  double ss = 0.0;
  for (double v : b) ss += (v - mean) * (v - mean);
  BlockingLevel l;
  l.level = level;
  l.blocks = static_cast<std::int64_t>(b.size());
  l.err = std::sqrt(ss / (m * (m - 1.0)));
  l.err_of_err = l.err / std::sqrt(2.0 * (m - 1.0));
  return l;
}
}  // namespace

BlockingError blocking_error(const std::vector<double>& samples, int min_blocks) {
  BlockingError e;
  std::vector<double> b = samples;
  for (int k = 0; b.size() >= 2; ++k) {
    e.levels.push_back(level_error(b, k));
    for (std::size_t i = 0; i + 1 < b.size(); i += 2) b[i / 2] = 0.5 * (b[i] + b[i + 1]);
    b.resize(b.size() / 2);
  }
  if (e.levels.empty()) return e;
  e.err_naive = e.levels.front().err;
  const double n = static_cast<double>(samples.size());
  const double err0 = e.levels.front().err;
  // A series constant but for rounding (err_0 within 1e-12 of its size, e.g. the Einstein
  // term 5 phi/2 summed over the particles) has nothing to block: settled at level 0.
  double mean = 0.0;
  for (double v : samples) mean += v / n;
  const bool constant = err0 <= 1e-12 * std::abs(mean);
  for (const BlockingLevel& l : e.levels) {
    if (l.blocks < min_blocks) break;
    e.level = l.level;
    e.err = l.err;
    // B^3 > 2 n (err_k / err_0)^4 with B = 2^k.
    const double ratio = constant ? 0.0 : l.err / err0;
    if (std::pow(2.0, 3.0 * l.level) > 2.0 * n * std::pow(ratio, 4)) {
      e.plateau = true;
      break;
    }
  }
  return e;
}

}  // namespace densa::engine
