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

// What the threads of the force pass's team spent waiting for one another, in thread-seconds
// (summed over the threads): at the barrier after the opening (the drift), at the barrier after
// the pair pass, and from finishing their particle pass to the end of the parallel region (the
// join); and team_seconds, the threads' whole time in those regions (team size x wall time).
// Zero with one thread. Unlike the pair pass's load imbalance, which compares the threads'
// busy times summed over many steps, these are the losses step by step: a thread that is slower
// on one step and faster on the next is balanced in the sums, and yet the other waited twice
// (docs/performance.md, "Profiling a run").
struct TeamWaits {
  double after_opening = 0.0, after_pairs = 0.0, at_end = 0.0, team_seconds = 0.0;
  double total() const { return after_opening + after_pairs + at_end; }
  // The waits as a fraction of the threads' time in the regions (0 when there was no team).
  double share() const { return team_seconds > 0.0 ? total() / team_seconds : 0.0; }
  TeamWaits since(const TeamWaits& before) const {
    return {after_opening - before.after_opening, after_pairs - before.after_pairs,
            at_end - before.at_end, team_seconds - before.team_seconds};
  }
};

// One thread's time in each part of the force pass's parallel region, in seconds summed over
// the evaluations: its drift (the opening), its pair pass and its particle pass, and its three
// waits (as in TeamWaits). Recorded in a team only. Where the load imbalance and the team's waits
// say how much the threads lost, these say which thread was late in which part
// (densa bench --per-thread; docs/performance.md, "Profiling a run").
struct ThreadPhases {
  double opening = 0.0, pairs = 0.0, particles = 0.0;
  double wait_after_opening = 0.0, wait_after_pairs = 0.0, wait_at_end = 0.0;
  ThreadPhases since(const ThreadPhases& before) const {
    return {opening - before.opening,
            pairs - before.pairs,
            particles - before.particles,
            wait_after_opening - before.wait_after_opening,
            wait_after_pairs - before.wait_after_pairs,
            wait_at_end - before.wait_at_end};
  }
};

}  // namespace densa::engine
