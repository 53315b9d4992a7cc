#include "engine/observables/velocity_correlation.hpp"

#include <Eigen/QR>
#include <cmath>

namespace densa::engine {

void VelocityCorrelation::add_sample(const std::vector<Vec3>& position, const std::vector<Vec3>& v,
                                     const LeesEdwardsBox& box) {
  const std::size_t n = position.size();
  const int nb = bins();
  const double inv_dr = nb / r_max_;
  // Fluctuations about the box mean: a uniform drift (e.g. the net active force of a finite
  // active set) would otherwise add a constant to c(r) at every distance.
  Vec3 mean{};
  for (const auto& u : v) mean += u;
  mean *= 1.0 / static_cast<double>(n);
  std::vector<Vec3> du(n);
  for (std::size_t i = 0; i < n; ++i) du[i] = v[i] - mean;
  // Serial O(N^2): runs at the analysis cadence only.
  for (std::size_t i = 0; i < n; ++i) {
    msq_ += norm2(du[i]) / static_cast<double>(n);
    for (std::size_t j = i + 1; j < n; ++j) {
      const double r = norm(box.minimum_image(position[i], position[j]).r);
      if (r >= r_max_) continue;
      const int b = static_cast<int>(r * inv_dr);
      sum_[b] += 2.0 * dot(du[i], du[j]);
      count_[b] += 2.0;
    }
  }
  ++samples_;
}

double VelocityCorrelation::pairs_from(double r_min) const {
  double pairs = 0.0;
  for (int b = 0; b < bins(); ++b)
    if (bin_centre(b) >= r_min) pairs += count_[b];
  return pairs;
}

void VelocityCorrelation::add(const VelocityCorrelation& other) {
  for (std::size_t b = 0; b < sum_.size() && b < other.sum_.size(); ++b) {
    sum_[b] += other.sum_[b];
    count_[b] += other.count_[b];
  }
  samples_ += other.samples_;
  msq_ += other.msq_;
}

std::optional<double> VelocityCorrelation::fit_length(double r_min, double floor) const {
  // The fitted bins: from r_min, while c stays above `floor` times the first of them.
  std::vector<double> r, ln_c;
  double first = 0.0;
  for (int b = 0; b < bins(); ++b) {
    if (bin_centre(b) < r_min || count_[b] <= 0) continue;
    const double c = value(b);
    if (r.empty()) {
      if (c <= 0.0) return std::nullopt;
      first = c;
    }
    if (c <= floor * first) break;
    r.push_back(bin_centre(b));
    ln_c.push_back(std::log(c));
  }
  if (r.size() < 3) return std::nullopt;
  // ln c = ln A - r/xi in the least-squares sense: the Householder QR of the design matrix
  // [1 r] (no normal equations, whose 2x2 determinant cancels when the bins lie far from r = 0).
  const auto m = static_cast<Eigen::Index>(r.size());
  Eigen::MatrixX2d design(m, 2);
  design.col(0).setOnes();
  design.col(1) = Eigen::Map<const Eigen::VectorXd>(r.data(), m);
  const Eigen::Vector2d coefficients =
      design.householderQr().solve(Eigen::Map<const Eigen::VectorXd>(ln_c.data(), m));
  const double slope = coefficients(1);
  if (!(slope < 0.0)) return std::nullopt;
  return -1.0 / slope;
}

}  // namespace densa::engine
