// Simulation::refresh() evaluates the forces of the current state and changes nothing: no time
// passes, so the contact springs take no increment, and calling it again gives the same bits.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <utility>

#include "engine/force_pass/pair_forces.hpp"
#include "engine/simulation.hpp"

namespace densa {
namespace {

using engine::Vec3;

// The state by particle id (a neighbour build may sort the store) and the springs by the
// pair's ids.
struct Snapshot {
  std::map<std::int64_t, std::array<Vec3, 5>> particle;  // position, velocity, omega, F, T
  std::map<std::pair<std::int64_t, std::int64_t>, Vec3> spring;
};

Snapshot snapshot(const engine::Simulation& sim) {
  Snapshot s;
  const auto& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    s.particle[p.id[i]] = {p.position[i], p.velocity[i], p.omega[i], p.force[i], p.torque[i]};
  const auto& pairs = sim.pairs();
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const Vec3& xi = pairs.history()[k];
    if (xi.x == 0.0 && xi.y == 0.0 && xi.z == 0.0) continue;
    std::int64_t a = p.id[pairs.first()[k]], b = p.id[pairs.second()[k]];
    if (a > b) std::swap(a, b);
    s.spring[{a, b}] = xi;
  }
  return s;
}

bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof(Vec3)) == 0; }

// Fields 0..fields-1 of every particle, and every spring, to the bit.
void expect_same(const Snapshot& a, const Snapshot& b, int fields, const char* what) {
  ASSERT_EQ(a.particle.size(), b.particle.size()) << what;
  for (const auto& [id, f] : a.particle)
    for (int q = 0; q < fields; ++q)
      EXPECT_TRUE(
          same_bits(f[static_cast<std::size_t>(q)], b.particle.at(id)[static_cast<std::size_t>(q)]))
          << what << ": particle " << id << " field " << q;
  ASSERT_EQ(a.spring.size(), b.spring.size()) << what;
  for (const auto& [ids, xi] : a.spring) {
    ASSERT_TRUE(b.spring.count(ids)) << what << ": pair " << ids.first << "-" << ids.second;
    EXPECT_TRUE(same_bits(xi, b.spring.at(ids)))
        << what << ": spring of " << ids.first << "-" << ids.second;
  }
}

engine::Parameters dense_frictional_system() {
  engine::Parameters p;
  p.system.n = 300;
  p.system.phi = 0.58;
  p.shear.rate = 1e-3;
  p.contact.friction = 1.0;
  return p;
}

std::size_t contacts(const engine::Simulation& sim) {
  std::size_t c = 0;
  for (std::uint8_t s : sim.forces().pair_forces().state) c += (s & engine::kPairContact) ? 1 : 0;
  return c;
}

TEST(Refresh, ANewSimulationStartsWithRelaxedSprings) {
  // The packing has touching pairs moving with the shear flow; the forces at t = 0 are those
  // of springs that have not been stretched.
  engine::Simulation sim(dense_frictional_system());
  ASSERT_GT(contacts(sim), 0u);
  EXPECT_TRUE(snapshot(sim).spring.empty());
}

TEST(Refresh, LeavesTheStateAndTheSpringsUnchangedHoweverOftenItIsCalled) {
  engine::Simulation sim(dense_frictional_system());
  sim.run_steps(400);
  const Snapshot stepped = snapshot(sim);
  ASSERT_GT(stepped.spring.size(), 10u);
  sim.refresh();
  const Snapshot once = snapshot(sim);
  sim.refresh();
  const Snapshot twice = snapshot(sim);
  // Positions, velocities, spins and springs as the step left them; all five fields, forces
  // included, the same after the second refresh as after the first. (The forces are not the
  // step's: it evaluated them at the half-step velocities.)
  expect_same(stepped, once, 3, "after one refresh");
  expect_same(once, twice, 5, "after two refreshes");
}

}  // namespace
}  // namespace densa
