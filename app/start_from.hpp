// `densa run CONFIG --from RUN_DIR|CHECKPOINT` (docs/sweeps.md, "Starting from another state"):
// a new run with new parameters from a saved state — positions, velocities, spins and the
// contact springs of the pair list. The system cannot change: system.n, system.radii,
// system.fractions and system.phi (the box) must be the saved run's (exit 2 naming the key).
// Everything else may: activity, friction, stiffness, lubrication, rate, density (the masses
// follow), seed (the active set is chosen anew from the new config's seed and active.fraction).
//
// The clock is kept: the run goes on from the saved strain γ0 (the Lees–Edwards offset
// γ0 L mod L of the saved images, which a reset could not keep without breaking every contact
// across the boundary), its thermo rows start at γ0 and shear.strain is the strain at which it
// ends (it must exceed γ0). With the new time step the step count is round(γ0 / (γ̇ dt)), so the
// clock moves by less than half a step. When analysis.steady_start is negative (the default)
// the steady window starts half-way between γ0 and shear.strain. With shear.rate = 0 strains
// are times, as everywhere.
#pragma once

#include <filesystem>
#include <memory>

#include "engine/simulation.hpp"

namespace densa::app {

// The checkpoint that `from` names: RUN_DIR/checkpoint.bin, or the file itself.
std::filesystem::path checkpoint_of(const std::filesystem::path& from);

// InputError (exit 2) when a run with parameters p cannot start from the checkpoint: another
// system (naming the key), or a shear.strain not beyond the saved one.
void check_start_from(const engine::Parameters& p, const std::filesystem::path& from);

// The simulation of the new run (p validated), from the saved state; `out`, the new run's
// directory, must not be the one it starts from.
std::unique_ptr<engine::Simulation> simulation_from(const engine::Parameters& p,
                                                    const std::filesystem::path& from,
                                                    const std::filesystem::path& out);

}  // namespace densa::app
