// The progress of a run, as `densa run` and `densa resume` show it between thermo rows: the
// step, the strain, the speed of this process and the time left at that speed (HOOMD-blue's TPS
// and ETA). On a terminal the line is updated in place; otherwise printed every
// output.progress_seconds.
#pragma once

#include <cstdint>
#include <string>

namespace densa::app {

struct Progress {
  std::int64_t step = 0, total_steps = 0;
  double strain = 0.0, target_strain = 0.0;
  double steps_per_second = 0.0;  // this process's; <= 0: not measured yet
};

// "step 1200/5000 (24.0 %)  strain 0.0024/0.01  5861 steps/s  ETA 0:00:01"; the speed and ETA
// read "n/a" before the first measurement.
std::string progress_text(const Progress& p);

// Seconds as H:MM:SS (hours grow past 99 as needed); "n/a" for a negative or non-finite time.
std::string clock_text(double seconds);

}  // namespace densa::app
