// Structure-of-arrays particle store (as in Cabana). One owner; every per-particle field is a
// named array; permute() reorders all of them together (the spatial sort uses it).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/physics/tumble_clock.hpp"
#include "engine/state/lees_edwards_box.hpp"
#include "engine/vec3.hpp"

namespace densa::engine {

// A sphere's mass m = 4/3 pi rho a^3 and moment of inertia I = 2/5 m a^2
// (docs/model.md, "Particles and flow"): what the packing gives every particle and what a
// checkpoint's masses are checked against.
// V = (4 pi / 3) a^3: the factor, for the masses here and the box volume of
// engine/state/packing.cpp.
constexpr double kSphereVolumeFactor = 4.0 / 3.0 * M_PI;
inline double sphere_mass(double density, double a) {
  return kSphereVolumeFactor * density * a * a * a;
}
inline double sphere_inertia(double mass, double a) { return 0.4 * mass * a * a; }

struct ParticleStore {
  std::vector<Vec3> position;      // in [0, L)^3
  std::vector<Vec3> velocity;      // lab-frame velocity u_i
  std::vector<Vec3> omega;         // angular velocity
  std::vector<Vec3> force;         // total force of the last evaluation
  std::vector<Vec3> torque;        // total torque of the last evaluation
  std::vector<Vec3> displacement;  // non-affine sum of u dt since the last neighbour build
  // The non-affine displacement from the start of the run to the last neighbour build (the
  // builds add `displacement` in): + displacement, to now (docs/model.md, "Unwrapped positions").
  std::vector<Vec3> nonaffine_before_build;
  // The lengths wrapping moved each particle by: LeesEdwardsBox::unwrap(position, image) is its
  // unwrapped position.
  std::vector<PeriodicImage> image;
  std::vector<Vec3> external_force;  // constant body force (0 by default; tests, probes)
  // One radius, mass and moment of inertia per size class (`type`): the force pass takes them
  // per class at each neighbour build (engine/state/size_classes.hpp); Simulation::refresh() after
  // a change.
  std::vector<double> radius;
  std::vector<double> mass;
  std::vector<double> inertia;
  std::vector<std::int64_t> id;    // stable id, 0..N-1, survives sorting
  std::vector<std::int32_t> type;  // size class: 0 small, 1 large
  std::vector<std::uint8_t> active;
  std::vector<TumbleClock> tumble;  // the activity's per-particle clock
  // An active particle's unwrapped position when its run began (the swim stress,
  // engine/observables/stress.hpp).
  std::vector<Vec3> run_origin;

  std::size_t size() const { return position.size(); }
  void resize(std::size_t n);
  // new[k] = old[order[k]] for every field.
  void permute(const std::vector<std::uint32_t>& order);
};

}  // namespace densa::engine
