// The two ways a run can fail, mapped to exit codes by the entry point (README, "Running"):
// InputError -> 2 (bad config, CLI, unreadable file), PhysicsError -> 3 (NaN, explosion).
#pragma once

#include <stdexcept>
#include <string>

namespace densa {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct PhysicsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace densa
