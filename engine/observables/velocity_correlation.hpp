// Velocity correlation of the non-affine velocities (docs/model.md, "Stress and observables"; the
// paper's Fig. 3(c)):
//   c(r) = sum_{i != j} u_i . u_j delta(|r_ij| - r) / sum_{i != j} delta(|r_ij| - r),
// with u_i taken relative to the instantaneous box mean of the non-affine velocities,
// binned in r up to L/2 (Lees–Edwards minimum image), accumulated over samples; and its
// length xi from a fit c(r) ~ A exp(-r/xi).
#pragma once

#include <limits>
#include <optional>
#include <vector>

#include "engine/state/lees_edwards_box.hpp"
#include "engine/vec3.hpp"

namespace densa::engine {

class VelocityCorrelation {
 public:
  VelocityCorrelation() = default;
  VelocityCorrelation(double r_max, int bins) : r_max_(r_max), sum_(bins, 0.0), count_(bins, 0.0) {}

  void add_sample(const std::vector<Vec3>& position, const std::vector<Vec3>& v,
                  const LeesEdwardsBox& box);

  // Adds the samples of `other` (the same r_max and bins): c(r) over both sets of samples.
  void add(const VelocityCorrelation& other);

  int bins() const { return static_cast<int>(sum_.size()); }
  double bin_centre(int b) const { return (b + 0.5) * r_max_ / bins(); }
  // c(r) of bin b; NaN for a bin without pairs.
  double value(int b) const {
    return count_[b] > 0 ? sum_[b] / count_[b] : std::numeric_limits<double>::quiet_NaN();
  }
  double pair_count(int b) const { return count_[b]; }
  int samples() const { return samples_; }
  // <|u|^2> over the samples; NaN before the first.
  double mean_square() const {
    return samples_ > 0 ? msq_ / samples_ : std::numeric_limits<double>::quiet_NaN();
  }
  // Pairs counted in the bins whose centre lies at or beyond r_min.
  double pairs_from(double r_min) const;

  // Least-squares fit of ln c(r) = ln A - r/xi over the bins from r_min while c stays above
  // `floor` times its first fitted value. None when fewer than 3 bins qualify or c does not
  // decay.
  std::optional<double> fit_length(double r_min, double floor = 0.05) const;

  // Raw accumulators (checkpoints).
  std::vector<double>& sums() { return sum_; }
  std::vector<double>& counts() { return count_; }
  int& sample_count() { return samples_; }
  double& mean_square_sum() { return msq_; }
  double r_max() const { return r_max_; }

 private:
  double r_max_ = 1.0;
  std::vector<double> sum_, count_;
  int samples_ = 0;
  double msq_ = 0.0;
};

}  // namespace densa::engine
