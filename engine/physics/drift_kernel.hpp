// One particle's opening half kick and drift of velocity Verlet (docs/model.md, "Dynamics"):
//   u += dt/2 F/m,  w += dt/2 T/I,  r += dt u  (wrapped through the Lees–Edwards box, which
//   counts the particle's images; m and I of the particle's size class),
// and the non-affine displacement (u - rate y x) dt that the skin criterion adds up. Drift::run
// applies it to every particle before a step's pair pass; inside a batch of steps
// (Simulation::run_steps) the particle pass of one step applies it to each particle right after
// that particle's closing half kick, for the next step (1.01-1.03 times as fast, N = 10^3 to
// 10^6, bench/compare_builds.sh; docs/performance.md, "The passes over particles"). The same
// arithmetic in the same order either way, so the same bits.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "engine/state/lees_edwards_box.hpp"
#include "engine/vec3.hpp"

namespace densa::engine {

// A thread's largest squared non-affine displacement since the list was built, and whether its
// positions and velocities are all numbers: one cache line each.
struct alignas(64) DriftResult {
  double max_disp2 = 0.0;
  bool finite = true;
};

struct DriftKernel {
  Vec3* position = nullptr;
  Vec3* velocity = nullptr;
  Vec3* omega = nullptr;
  Vec3* displacement = nullptr;
  PeriodicImage* image = nullptr;
  const Vec3* force = nullptr;
  const Vec3* torque = nullptr;
  const std::int32_t* type = nullptr;
  LeesEdwardsBox box;  // at the time the drift ends
  double dt = 0.0, rate = 0.0;
  double kick_of[2] = {0.0, 0.0}, spin_kick_of[2] = {0.0, 0.0};  // dt/2m, dt/2I per size class

  // Particle i; disp2 and ok gather the thread's skin criterion and health.
  __attribute__((always_inline)) void operator()(std::size_t i, double& disp2, bool& ok) const {
    take(i, velocity[i], omega[i], force[i], torque[i], disp2, ok);
  }
  // The same from its velocity u and spin w and its force f and torque t at hand (the fused
  // particle pass: what it just computed, in registers, not reloaded from the stores it just made,
  // which would wait on them); stores u and w.
  __attribute__((always_inline)) void take(std::size_t i, Vec3 u, Vec3 w, const Vec3& f,
                                           const Vec3& t, double& disp2, bool& ok) const {
    const int cls = type[i] & 1;
    u += kick_of[cls] * f;
    w += spin_kick_of[cls] * t;
    // Non-affine displacement (for the skin criterion): (u - rate y x) dt.
    displacement[i] += dt * nonaffine_velocity(u, position[i], rate);
    disp2 = std::max(disp2, norm2(displacement[i]));
    Vec3 r = position[i] + dt * u;
    box.wrap(r, u, image[i]);
    position[i] = r;
    velocity[i] = u;
    omega[i] = w;
    ok &= std::isfinite(r.x + r.y + r.z + u.x + u.y + u.z);  // no branch: & not &&
  }
};

}  // namespace densa::engine
