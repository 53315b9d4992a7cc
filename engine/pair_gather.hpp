// What the pair pass reads of the two particles of a pair, and where it reads it from
// (docs/performance.md, "What makes it fast"). The store keeps position, velocity, spin and
// size class in four arrays, so a partner costs four cache lines. Once those arrays outgrow L2
// the partners are gathered from L3 or memory, and the force pass reads them from a packed copy
// instead, 80 bytes a particle: two cache lines. The drift of the step writes the copy while it
// has the values in registers (Simulation::step); the force pass fills it itself otherwise.
// The copy holds the same values, so the results are the same bits from either source.
#pragma once

#include <cstdint>

#include "engine/vec3.hpp"

namespace densa::engine {

struct alignas(16) PairGather {
  Vec3 position;
  Vec3 velocity;  // the half-step velocity the forces use
  Vec3 omega;
  std::int32_t type;
  std::int32_t unused = 0;
};
// At any 16-byte-aligned start, one record covers exactly two 64-byte lines.
static_assert(sizeof(PairGather) == 80);

// The pair pass's reads, from the store's arrays.
struct StoreFields {
  const Vec3* position_of;
  const Vec3* velocity_of;
  const Vec3* omega_of;
  const std::int32_t* type_of;

  const Vec3& position(std::uint32_t i) const { return position_of[i]; }
  const Vec3& velocity(std::uint32_t i) const { return velocity_of[i]; }
  const Vec3& omega(std::uint32_t i) const { return omega_of[i]; }
  std::int32_t type(std::uint32_t i) const { return type_of[i]; }
  void prefetch(std::uint32_t j) const {
    __builtin_prefetch(&position_of[j]);
    __builtin_prefetch(&velocity_of[j]);
    __builtin_prefetch(&omega_of[j]);
    __builtin_prefetch(&type_of[j]);
  }
};

// The same reads, from the packed copy.
struct PackedFields {
  const PairGather* gather;

  const Vec3& position(std::uint32_t i) const { return gather[i].position; }
  const Vec3& velocity(std::uint32_t i) const { return gather[i].velocity; }
  const Vec3& omega(std::uint32_t i) const { return gather[i].omega; }
  std::int32_t type(std::uint32_t i) const { return gather[i].type; }
  void prefetch(std::uint32_t j) const {
    const char* record = reinterpret_cast<const char*>(&gather[j]);
    __builtin_prefetch(record);
    __builtin_prefetch(record + sizeof(PairGather) - 1);
  }
};

}  // namespace densa::engine
