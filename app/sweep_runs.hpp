// The runs of a sweep (app/sweep_spec.hpp): every state point with every seed (1..replicas, or
// the base config's own), each named after its values (app/sweep_run_name.hpp), its config built
// as `densa run BASE --set ...` builds it (the base, then [sweep.set], then the point's values)
// and validated as `densa run` validates it. An error names the line of the sweep file that set
// the value at fault, and the run.
#pragma once

#include <string>
#include <vector>

#include "app/sweep_grid.hpp"
#include "app/sweep_spec.hpp"
#include "engine/parameters.hpp"

namespace densa::app::sweep_file {

// Appends the runs of `points` to spec.runs; spec.base, spec.varied_keys and spec.replicas are
// read. `file` is the sweep file as the messages name it. Two runs that would share a directory
// are refused.
void add_runs(SweepSpec& spec, const std::string& file, const engine::Parameters& base,
              const Assignment& set, const std::vector<StatePoint>& points, bool seed_varied);

}  // namespace densa::app::sweep_file
