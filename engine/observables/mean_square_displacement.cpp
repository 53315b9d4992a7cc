#include "engine/observables/mean_square_displacement.hpp"

#include <fmt/format.h>

#include <cmath>

#include "engine/errors.hpp"

namespace densa::engine {

void MeanSquareDisplacement::add_sample(double time, double strain, std::vector<Vec3> d) {
  if (!d_.empty() && d.size() != d_.front().size())
    throw InputError(
        fmt::format("a sample of {} particles after samples of {}", d.size(), d_.front().size()));
  time_.push_back(time);
  strain_.push_back(strain);
  d_.push_back(std::move(d));
}

bool MeanSquareDisplacement::equally_spaced() const {
  if (samples() < 3) return true;
  const double spacing = (time_.back() - time_.front()) / static_cast<double>(samples() - 1);
  for (std::size_t s = 1; s < samples(); ++s)
    if (!(std::abs(time_[s] - time_[s - 1] - spacing) <= 1e-6 * std::abs(spacing))) return false;
  return true;
}

// Every pair of samples (s, s + l) for s from `from`, `step` apart, up to `to` as the last end.
MeanSquareDisplacement::Lag MeanSquareDisplacement::between(std::size_t from, std::size_t to,
                                                            std::size_t step) const {
  Lag lag;
  const std::size_t l = to - from;
  Vec3 sum{};
  double dt = 0.0, dstrain = 0.0;
  for (std::size_t s = from; s + l < samples(); s += step) {
    const auto& a = d_[s];
    const auto& b = d_[s + l];
    for (std::size_t i = 0; i < a.size(); ++i) {
      const Vec3 d = b[i] - a[i];
      sum += Vec3{d.x * d.x, d.y * d.y, d.z * d.z};
    }
    dt += time_[s + l] - time_[s];
    dstrain += strain_[s + l] - strain_[s];
    ++lag.origins;
    if (step == 0) break;
  }
  const std::size_t n = d_.empty() ? 0 : d_.front().size();
  if (lag.origins == 0 || n == 0) return lag;
  const double norm = 1.0 / static_cast<double>(lag.origins * n);
  lag.components = norm * sum;
  lag.msd = lag.components.x + lag.components.y + lag.components.z;
  lag.time = dt / static_cast<double>(lag.origins);
  lag.strain = dstrain / static_cast<double>(lag.origins);
  return lag;
}

std::vector<MeanSquareDisplacement::Lag> MeanSquareDisplacement::lags() const {
  std::vector<Lag> out;
  const std::size_t step = equally_spaced() ? 1 : 0;
  for (std::size_t l = 1; l < samples(); ++l) out.push_back(between(0, l, step));
  return out;
}

MeanSquareDisplacement::Lag MeanSquareDisplacement::whole_window() const {
  if (samples() < 2) return Lag{};
  return between(0, samples() - 1, 0);
}

}  // namespace densa::engine
