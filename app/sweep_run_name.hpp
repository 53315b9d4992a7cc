// The directory name of a run of a sweep (docs/sweeps.md): the varied keys' short names and
// values in the order the sweep file varies them, joined by '_', then the seed unless the seed
// is varied: "phi0.56_fa0.1_s1".
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "app/sweep_spec.hpp"

namespace densa::app {

// The short name of a config key in directory names: "system.phi" -> "phi", "active.force" ->
// "fa", "active.fraction" -> "ca", "active.persistence" -> "tau", "contact.friction" -> "mu";
// other keys by their name after the section.
std::string key_label(const std::string& key);

// The characters a directory name keeps; others become '_'.
std::string safe_name(const std::string& s);

// A number as it appears in a directory name: 6 significant digits, "0.56", "1e-05".
std::string number_label(double v);

// The label of each varied key: its short name, or "section_key" where two varied keys would
// share one.
std::map<std::string, std::string> varied_labels(const std::vector<std::string>& varied_keys);

// The name of the run with `values` (in the order of the varied keys) and `seed`; the seed is
// left out of the name when the sweep varies it.
std::string run_dir_name(const std::vector<SweepValue>& values,
                         const std::map<std::string, std::string>& labels, std::int64_t seed,
                         bool seed_varied);

}  // namespace densa::app
