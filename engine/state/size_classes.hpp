// The two size classes of the bidisperse model (docs/model.md, "Particles and flow"): one
// radius, mass and moment of inertia per class (type & 1), taken from the store. The passes
// over particles read these few values instead of three per-particle arrays, and compute
// dt/2m, dt/2I and the drag coefficients once per pass instead of dividing per particle: the
// per-particle pass takes 0.91-0.94 and the drift 0.90-0.93 of the time they take with
// per-particle arrays, more for the divisions saved than for the bytes (docs/performance.md,
// "The passes over particles").
#pragma once

#include "engine/state/particle_store.hpp"

namespace densa::engine {

struct SizeClasses {
  double radius[2] = {1.0, 1.0};
  double mass[2] = {1.0, 1.0};
  double inertia[2] = {1.0, 1.0};
  bool present[2] = {false, false};
};

// The store's classes. Throws InputError when a class holds two radii, two masses or two
// moments of inertia (naming the class, the quantity and both values): the engine keeps one of
// each per class. A class with no particle keeps radius, mass and inertia 1.
SizeClasses size_classes_of(const ParticleStore& particles);

}  // namespace densa::engine
