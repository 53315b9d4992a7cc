// Builds the plain io::Frame (particles, contacts, box) from the simulation state: the one
// bridge from engine types to the writers and the renderer.
#pragma once

#include "engine/simulation.hpp"
#include "io/frames.hpp"

namespace densa::io {

// Contacts only, or contacts plus lubrication-only pairs (flagged) when include_lubrication.
Frame make_frame(const engine::Simulation& sim, bool include_lubrication);

}  // namespace densa::io
