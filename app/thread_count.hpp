// The size of the OpenMP team of a run, a resume or a benchmark: the checks of a requested
// count, and the warning when the team outnumbers the CPUs the process may run on.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>

namespace densa::app {

// Refuses (densa::InputError naming `what`, e.g. "--threads") a count below `minimum`.
void check_thread_count(std::int64_t count, std::int64_t minimum, const std::string& what);

// The CPUs this process may run on (omp_get_num_procs: the affinity mask, so `taskset` counts).
int available_cpus();

// "" when `threads` <= `cpus`; otherwise the warning that says what oversubscription costs.
std::string oversubscription_warning(int threads, int cpus);

// Sets the OpenMP thread count (0: keep OpenMP's default, e.g. OMP_NUM_THREADS), returns the
// count in use, and writes oversubscription_warning to `warn` when there is one.
int use_threads(int requested, std::ostream& warn);

}  // namespace densa::app
