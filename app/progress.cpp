#include "app/progress.hpp"

#include <fmt/format.h>

#include <cmath>

namespace densa::app {

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "n/a";
  const auto s = static_cast<long long>(std::llround(seconds));
  return fmt::format("{}:{:02d}:{:02d}", s / 3600, (s / 60) % 60, s % 60);
}

std::string progress_text(const Progress& p) {
  const double done = p.total_steps > 0
                          ? 100.0 * static_cast<double>(p.step) / static_cast<double>(p.total_steps)
                          : 100.0;
  const bool measured = p.steps_per_second > 0.0 && std::isfinite(p.steps_per_second);
  const double left = static_cast<double>(p.total_steps - p.step);
  return fmt::format("step {}/{} ({:.1f} %)  strain {:.6g}/{:.6g}  {} steps/s  ETA {}", p.step,
                     p.total_steps, done, p.strain, p.target_strain,
                     measured ? fmt::format("{:.4g}", p.steps_per_second) : std::string("n/a"),
                     measured ? clock_text(left / p.steps_per_second) : std::string("n/a"));
}

}  // namespace densa::app
