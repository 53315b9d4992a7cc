#include "app/thread_count.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <limits>
#include <ostream>

#include "engine/errors.hpp"

namespace densa::app {

void check_thread_count(std::int64_t count, std::int64_t minimum, const std::string& what) {
  if (count < minimum)
    throw InputError(fmt::format("{} must be >= {}{} (got {})", what, minimum,
                                 minimum == 0 ? ", 0 for OpenMP's default" : "", count));
  if (count > std::numeric_limits<int>::max())
    throw InputError(fmt::format("{} = {} is not a thread count", what, count));
}

int available_cpus() { return omp_get_num_procs(); }

std::string oversubscription_warning(int threads, int cpus) {
  if (threads <= cpus) return {};
  // Measured (docs/performance.md, "Measuring on a noisy or virtual machine"): on one CPU,
  // 8 threads ran the full model 2.2x and 32 threads 6.4x slower than one thread
  // (taskset -c 0 densa bench full --threads 1 2 8 32 --steps 300 --warmup 50).
  return fmt::format(
      "warning: {} threads on {} CPU{}: every step's barriers then wait for threads that are not "
      "running, several times slower than {} thread{} (docs/performance.md); the results are "
      "the same",
      threads, cpus, cpus == 1 ? "" : "s", cpus, cpus == 1 ? "" : "s");
}

int use_threads(int requested, std::ostream& warn) {
  if (requested > 0) omp_set_num_threads(requested);
  const int threads = omp_get_max_threads();
  const std::string w = oversubscription_warning(threads, available_cpus());
  if (!w.empty()) warn << "densa: " << w << "\n";
  return threads;
}

}  // namespace densa::app
