// Wall-clock seconds spent in each part of the step loop (LAMMPS-style end-of-run breakdown).
#pragma once

namespace densa::engine {

struct KernelTimers {
  double neighbor = 0.0;   // cell list, Verlet rebuild, spatial sort
  double pair = 0.0;       // pair force kernel
  double reduce = 0.0;     // per-particle sums + one-body forces + the closing half kick
  double integrate = 0.0;  // velocity-Verlet opening half kick and drift
  double output = 0.0;     // thermo, analysis, writers, renders, checkpoints
  double total() const { return neighbor + pair + reduce + integrate + output; }
};

}  // namespace densa::engine
