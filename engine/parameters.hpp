// Every model and run parameter, with its default (docs/model.md gives each in brackets, README
// "Configuration" lists every key). io/config_key_table.cpp maps the TOML keys onto these fields
// one to one (section.key -> Parameters::section.key).
#pragma once

#include <cstdint>
#include <string>

namespace densa::engine {

struct SystemParams {
  std::int64_t n = 1000;
  double phi = 0.56;
  double radius_small = 1.0;
  double radius_large = 1.4;
  double fraction_small = 0.5;  // number fraction of small spheres
  std::int64_t seed = 1;
  double density = 1.0;
};

struct FluidParams {
  double viscosity = 0.1;
};

struct ContactParams {
  double kn = 1e4;
  double kt = 1e4;
  double friction = 1.0;  // mu_p
  // The friction law (docs/model.md, "Forces"): "constant" (Coulomb, |F_t| <= mu_p F_n, on every
  // contact) or "critical_load" (frictionless while F_n <= F_CL, then |F_t| <= mu_p (F_n - F_CL)).
  std::string friction_model = "constant";
  double critical_load = 0.0;  // F_CL, for friction_model = "critical_load"
};

struct LubricationParams {
  bool enabled = true;
  double h_cut = 0.5;   // cutoff gap, in units of a' = min(a_i, a_j)
  double h_min = 1e-3;  // regularisation gap, in units of a'
};

// The double-layer repulsion (docs/model.md, "Forces"; engine/physics/repulsion.hpp): off while
// force = 0.
struct RepulsionParams {
  double force = 0.0;    // F_R0
  double length = 0.02;  // Debye length lambda, in the units of the radii
  double cutoff = 7.0;   // range h_R, in units of lambda
};

struct ShearParams {
  double rate = 1e-3;
  double strain = 5.0;  // total strain of the run
};

struct ActiveParams {
  double fraction = 0.0;     // C_a
  double force = 0.0;        // F_a
  double persistence = 1.0;  // tau_p
  double start_strain = 0.0;
  std::string phase = "random";  // "random" | "synchronous" (the fixed clock's phases)
  std::string clock = "fixed";   // "fixed" (a tumble every tau_p) | "poisson" (at rate 1/tau_p)
  bool zero_net_force = false;   // subtract the active particles' mean active force
};

struct RunParams {
  double dt = 0.0;                // 0: derived from the parameters (engine/state/time_step.hpp)
  std::int64_t threads = 0;       // 0: OpenMP default
  double skin = 0.2;              // Verlet skin, in units of radius_small
  double max_overlap = 0.2;       // explosion threshold, overlap / a'
  bool force = false;             // accept a time step beyond the stability limit
  std::int64_t sort_every = 20;   // spatial sort every this many neighbour rebuilds (0: never)
  std::string prefetch = "auto";  // software prefetch in the force pass: "auto" (by size), "on",
                                  // "off" (engine/parallel/prefetch.hpp; never changes the results)
};

struct OutputParams {
  std::string dir = "out";
  double thermo_every = 0.01;
  double vtk_every = 0.0;
  double render_every = 0.0;
  double checkpoint_every = 1.0;
  double checkpoint_minutes = 10.0;  // wall-clock minutes between checkpoints (0: off)
  double progress_seconds = 30.0;    // seconds between progress lines off a terminal (0: off)
  bool vtk_lubrication_pairs = false;
};

struct AnalysisParams {
  double steady_start = -1.0;      // strain where the steady window starts; < 0: half of the run
  std::int64_t blocks = 8;         // fewest blocks of a blocking level for the error bars (>= 2)
  std::int64_t theta_blocks = 4;   // n_b, blocks per side for the suspension temperature
  double correlation_every = 0.1;  // strain between c(r) samples in the steady window (0: off)
  std::int64_t correlation_bins = 40;
};

struct Parameters {
  SystemParams system;
  FluidParams fluid;
  ContactParams contact;
  LubricationParams lubrication;
  RepulsionParams repulsion;
  ShearParams shear;
  ActiveParams active;
  RunParams run;
  OutputParams output;
  AnalysisParams analysis;
};

}  // namespace densa::engine
