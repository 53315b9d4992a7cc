// The threads' busy times in the pair pass over one balance window, for PairRanges::rebalance
// (docs/performance.md, "What makes it fast"). A window closes after kEvaluations force
// evaluations, or sooner once its pair passes took kSeconds (the slowest range's time per
// evaluation, summed): at N = 10^6 that is every evaluation, at 10^5 every third, at 10^4 every
// 20. What it offers the rebalancing is each range's median over the window (the lower one of
// an even count), so that with three evaluations or more one in which a thread was held up (an
// interrupt, the VM, another process) does not move the shares; an evaluation that alone fills
// a window takes 20 ms or more, against which a hold-up of a few milliseconds weighs less.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace densa::engine {

class BalanceWindow {
 public:
  static constexpr std::size_t kEvaluations = 20;
  static constexpr double kSeconds = 0.02;

  // For `ranges` ranges; a new count starts an empty window.
  void resize(std::size_t ranges) {
    if (ranges == ranges_) return;
    ranges_ = ranges;
    busy_.assign(ranges * kEvaluations, 0.0);
    evaluations_ = 0;
    seconds_ = 0.0;
  }
  std::size_t ranges() const { return ranges_; }

  // Range r's busy time in the current evaluation (each thread writes its range's slot).
  void record(std::size_t range, double seconds) {
    busy_[evaluations_ * ranges_ + range] = seconds;
  }

  // Ends the current evaluation. True when the window is complete: take typical() then restart().
  bool close_evaluation() {
    const double* now = busy_.data() + evaluations_ * ranges_;
    seconds_ += ranges_ ? *std::max_element(now, now + ranges_) : 0.0;
    ++evaluations_;
    return evaluations_ == kEvaluations || seconds_ >= kSeconds;
  }

  // Per range, the median of its busy times over the window's evaluations (the lower one of an
  // even count: of two, the shorter); 0 for a range that recorded nothing.
  const std::vector<double>& typical() {
    typical_.resize(ranges_);
    std::array<double, kEvaluations> times{};
    const std::size_t m = evaluations_;
    for (std::size_t r = 0; r < ranges_; ++r) {
      for (std::size_t e = 0; e < m; ++e) times[e] = busy_[e * ranges_ + r];
      const std::size_t mid = m ? (m - 1) / 2 : 0;
      std::nth_element(times.begin(), times.begin() + mid, times.begin() + m);
      typical_[r] = m ? times[mid] : 0.0;
    }
    return typical_;
  }

  void restart() {
    std::fill(busy_.begin(), busy_.end(), 0.0);
    evaluations_ = 0;
    seconds_ = 0.0;
  }
  std::size_t evaluations() const { return evaluations_; }

 private:
  std::size_t ranges_ = 0, evaluations_ = 0;
  double seconds_ = 0.0;
  std::vector<double> busy_;  // [evaluation * ranges + range]
  std::vector<double> typical_;
};

}  // namespace densa::engine
