// The [sweep.slurm] table of a sweep file (docs/sweeps.md, "The sweep file"): partition,
// time, account, job_name (one-line strings), extra (sbatch options), signal_seconds and
// max_parallel (integers). An unknown key or a value of the wrong kind is an InputError naming
// the file and the line.
#pragma once

#include <string>

#include "app/slurm_options.hpp"
#include "app/sweep_toml.hpp"

namespace densa::app::sweep_file {

// Reads `t` into `s` (the keys it does not give keep their value).
void read_slurm(const toml::table& t, const std::string& file, SlurmOptions& s);

}  // namespace densa::app::sweep_file
