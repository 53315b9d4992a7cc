// What a run directory holds (README "Output"): the files `densa run` writes, recognised by
// name. `densa run` refuses a directory that already holds a run's outputs unless told to
// overwrite it, and then removes exactly those files (a config or notes of the user's stay).
#pragma once

#include <filesystem>
#include <vector>

namespace densa::io {

// The files in `dir` that a run wrote: thermo.csv, summary.json, log.txt, config.toml,
// checkpoint.bin, checkpoint.prev.bin, checkpoint_failed.bin, failure.txt,
// velocity_correlation*.csv, the .pvd collections and their particles_/contacts_/box_*.vtu
// frames, render/chains_*.png, and any of these with ".tmp" appended. Sorted.
std::vector<std::filesystem::path> run_outputs(const std::filesystem::path& dir);

// Whether `dir` holds a run: any of those outputs but config.toml (which a user may have put
// there to run it).
bool holds_run(const std::filesystem::path& dir);

// Removes run_outputs(dir), and render/ when that leaves it empty. Throws InputError naming a
// file it cannot remove.
void remove_run_outputs(const std::filesystem::path& dir);

}  // namespace densa::io
