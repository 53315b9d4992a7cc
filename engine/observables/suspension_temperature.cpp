#include "engine/observables/suspension_temperature.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace densa::engine {

double block_velocity_fluctuation(const std::vector<Vec3>& position, const std::vector<Vec3>& v,
                                  double L, int nb) {
  const std::size_t nblocks = static_cast<std::size_t>(nb) * nb * nb;
  std::vector<Vec3> mean(nblocks);
  std::vector<double> sq(nblocks, 0.0);
  std::vector<int> count(nblocks, 0);
  std::vector<std::size_t> block(position.size());
  auto coord = [&](double x) {
    int c = static_cast<int>(std::floor(x / L * nb));
    return std::clamp(c, 0, nb - 1);
  };
  for (std::size_t i = 0; i < position.size(); ++i) {
    const Vec3& r = position[i];
    block[i] = static_cast<std::size_t>((coord(r.x) * nb + coord(r.y)) * nb + coord(r.z));
    mean[block[i]] += v[i];
    ++count[block[i]];
  }
  for (std::size_t b = 0; b < nblocks; ++b)
    if (count[b] > 0) mean[b] *= 1.0 / count[b];
  for (std::size_t i = 0; i < position.size(); ++i) sq[block[i]] += norm2(v[i] - mean[block[i]]);
  double sum = 0.0;
  int used = 0;
  for (std::size_t b = 0; b < nblocks; ++b) {
    if (count[b] < 2) continue;
    sum += std::sqrt(sq[b] / count[b]);
    ++used;
  }
  return used > 0 ? sum / used : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace densa::engine
