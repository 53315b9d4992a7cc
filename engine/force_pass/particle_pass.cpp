// ForceCompute's particle pass (engine/force_pass/force_compute.hpp, step 2), in its own file like
// the pair pass: each particle takes the pair forces summed for it (or sums its records in pair
// order), adds its one-body forces (Stokes drag, activity, the external force) and takes the
// closing half kick of velocity Verlet.
#include <cmath>

#include "engine/force_pass/force_compute.hpp"
#include "engine/parallel/prefetch.hpp"
#include "engine/physics/drag.hpp"

namespace densa::engine {

namespace {

// How many particles ahead the per-particle pass asks for the pair records, and whether it
// does: once the records are well beyond L2 (measured here: 16 L2s, between N = 3 x 10^4,
// 7 MB of records, where it was neutral, and 10^5, 24 MB, where the pass took 0.70 of its
// time; 0.72-0.76 at 10^6; +20 % at 10^4, where the records are still in a cache).
constexpr std::size_t kRecordPrefetchAhead = 4;
// How many particles ahead the per-particle pass asks for its own fields once they are beyond
// L2 (prefetch_particle_lines).
constexpr std::size_t kFieldsAhead = 8;

// How many particles ahead the per-particle pass asks for the records another thread wrote: a
// line from the other core takes 250-270 ns here, some 20 particles of the pass (2 threads, in
// one process: 24 ahead takes the pass 0.95 of its time with 8 ahead at N = 10^4).
constexpr std::size_t kRemoteRecordsAhead = 24;
// How many particles ahead the per-particle pass of a team asks for the lines it writes that the
// other thread had: the velocities and spins its pair pass read as partners, and the sums its
// pair pass added to (docs/performance.md, "Two threads": with the records 24 ahead, the
// pass's time 0.69 at N = 10^3 and 0.73 at 10^4 on 2 threads, the step 1.04 and 1.05).
constexpr std::size_t kSharedLinesAhead = 16;

#define DENSA_INLINE __attribute__((always_inline)) inline

// One thread's pass over its particles. What it reads repeatedly is a copy or a raw pointer held
// in this local object, and every member function is inlined by force (as the pair pass's
// PairLoop), so the compiler keeps them in registers.
struct ParticleLoop {
  ParticleStore& p;
  const LeesEdwardsBox& box;
  const Activity& activity;
  const PairSum* sum;  // the pair records
  const std::uint32_t* start;
  const std::uint32_t* incident;
  PairSum* particle_sum;
  const std::uint8_t* particle_cut;
  const std::uint32_t* records_start;
  const Vec3* velocity;
  const Vec3* omega;
  const Vec3* position;
  const TumbleClock* tumble;
  const std::int32_t* type;
  std::size_t n;
  bool detail, prefetch_records, prefetch_fields, active_on, next_drift;
  double half_kick, fa, runs;
  Vec3 mean_direction, vorticity;
  // Per size class (SizeClasses): the radius, the drag coefficients and the kicks' factors.
  double radius_of[2], drag_of[2], rotational_drag_of[2], kick_of[2], spin_kick_of[2];
  // The next step's opening half kick and drift, inside a batch of steps (FusedDrift): a local
  // copy, whose fields stay in registers.
  DriftKernel drift;
  double disp2 = 0.0;
  bool moved_finite = true;
  bool thread_finite = true;

  void set_classes(const SizeClasses& classes, double viscosity) {
    for (int c = 0; c < 2; ++c) {
      radius_of[c] = classes.radius[c];
      drag_of[c] = stokes_drag_coefficient(viscosity, classes.radius[c]);
      rotational_drag_of[c] = rotational_drag_coefficient(viscosity, classes.radius[c]);
      kick_of[c] = half_kick / classes.mass[c];
      spin_kick_of[c] = half_kick / classes.inertia[c];
    }
  }

  // Particle i's pair forces and torques per unit radius: the sum the pair pass added up for it,
  // in pair order (for a cut particle, its home range's pairs, the first terms; cleared for the
  // next evaluation), then its records, in pair order: the same sum. On a detail step, all of
  // them from the records.
  DENSA_INLINE void pair_sum(std::size_t i, Vec3& f, Vec3& t) {
    std::uint32_t records_from = start[i + 1];  // no records
    if (detail) {
      records_from = start[i];
      if (prefetch_records && i + kRecordPrefetchAhead < n)
        prefetch_pair_records(start[i + kRecordPrefetchAhead], start[i + kRecordPrefetchAhead + 1],
                              incident, sum);
    } else {
      f = particle_sum[i].force;
      t = particle_sum[i].torque_unit;
      particle_sum[i] = PairSum{};
      if (particle_cut && particle_cut[i]) records_from = records_start[i];
      prefetch_seams(i);
    }
    for (std::uint32_t e = records_from; e < start[i + 1]; ++e) {
      const std::uint32_t entry = incident[e];
      const PairSum& s = sum[entry >> 1];
      if (entry & 1U) {
        f -= s.force;
      } else {
        f += s.force;
      }
      t += s.torque_unit;
    }
  }

  // Records another thread wrote come from its cache, a round trip between cores each: asked for
  // a few particles ahead (docs/performance.md, "Two threads"). The closing kick's stores and the
  // sum's clearing wait for the lines the other thread holds (the particles near the seams of the
  // pair list), unless they are asked for first, for writing.
  DENSA_INLINE void prefetch_seams(std::size_t i) const {
    const std::size_t ahead = i + kRemoteRecordsAhead;
    if (particle_cut && ahead < n && (particle_cut[ahead] & kRecordsElsewhere))
      prefetch_pair_records(records_start[ahead], start[ahead + 1], incident, sum);
    if (particle_cut && i + kSharedLinesAhead < n)
      prefetch_shared_lines(i + kSharedLinesAhead, velocity, omega, particle_sum);
  }

  // The one-body forces on particle i (class cls): Stokes drag F = 6 pi eta a (U(r) - u),
  // T = 8 pi eta a^3 (Omega - w) (docs/model.md, "Forces"); activity F_a (e_i - <e>), <e> = 0
  // unless the net active force is zeroed (docs/model.md, "Activity"), a tumble keeping the
  // particle's unwrapped position as its run's origin; the external force.
  DENSA_INLINE void one_body_forces(std::size_t i, int cls, Vec3& f, Vec3& t) {
    f += drag_of[cls] * (box.flow_velocity(p.position[i]) - p.velocity[i]);
    t += rotational_drag_of[cls] * (vorticity - p.omega[i]);
    if (active_on && p.active[i])
      f += fa * (activity.run_direction(p.id[i], runs, p.tumble[i], p.run_origin[i], [&] {
             return box.unwrap(p.position[i], p.image[i]);
           }) - mean_direction);
    f += p.external_force[i];
  }

  // Closing half kick of velocity Verlet (docs/model.md, "Dynamics"), with f and t at hand; and
  // the next step's opening half kick and drift from the kicked velocity and spin in registers,
  // when the pass takes it. (A particle whose force is not a number stays where the step leaves
  // it, for the health check's diagnostic.)
  DENSA_INLINE void kick(std::size_t i, int cls, const Vec3& f, const Vec3& t, bool force_finite) {
    if (next_drift && force_finite) {
      // The positions the other thread read near the seams are asked back for writing, as the
      // drift does (engine/force_pass/drift.cpp).
      if (particle_cut && i + kSharedLinesAhead < n)
        prefetch_for_write(&p.position[i + kSharedLinesAhead]);
      drift.take(i, p.velocity[i] + kick_of[cls] * f, p.omega[i] + spin_kick_of[cls] * t, f, t,
                 disp2, moved_finite);
    } else if (half_kick > 0.0) {
      p.velocity[i] += kick_of[cls] * f;
      p.omega[i] += spin_kick_of[cls] * t;
    }
  }

  DENSA_INLINE void particle(std::size_t i) {
    Vec3 f{}, t{};
    if (prefetch_fields && i + kFieldsAhead < n) {
      const std::size_t ahead = i + kFieldsAhead;
      prefetch_particle_lines(ahead, particle_sum, velocity, omega, position,
                              active_on ? &tumble[ahead] : nullptr);
    }
    pair_sum(i, f, t);
    const int cls = type[i] & 1;
    t *= radius_of[cls];
    one_body_forces(i, cls, f, t);
    p.force[i] = f;
    p.torque[i] = t;
    const bool force_finite = std::isfinite(f.x + f.y + f.z + t.x + t.y + t.z);
    thread_finite &= force_finite;
    kick(i, cls, f, t, force_finite);
  }
};

#undef DENSA_INLINE

}  // namespace

bool ForceCompute::particle_pass(ParticleStore& p, const PairList& pairs, const LeesEdwardsBox& box,
                                 const Activity& activity, double time, double half_kick,
                                 bool detail, std::size_t me, std::size_t team,
                                 bool take_next_drift) {
  ParticleLoop loop{p,
                    box,
                    activity,
                    pair_forces_.sum.data(),
                    pairs.incident_start().data(),
                    pairs.incident().data(),
                    particle_sum_.data(),
                    ranges_.particle_cuts(),
                    ranges_.records_from(),
                    p.velocity.data(),
                    p.omega.data(),
                    p.position.data(),
                    p.tumble.data(),
                    p.type.data(),
                    p.size(),
                    detail,
                    prefetch_.records(),
                    // The pass's own fields are asked for at the size where the pair pass asks
                    // for the partners' (the per-particle fields overflow L2).
                    prefetch_.partners(),
                    activity.on_at(time),
                    take_next_drift && fused_drift_.armed(),
                    half_kick,
                    activity.force(),
                    activity.runs_since_start(time),
                    activity.mean_direction(),
                    box.flow_vorticity(),
                    {},
                    {},
                    {},
                    {},
                    {},
                    {}};
  loop.set_classes(classes_, viscosity_);
  if (loop.next_drift) loop.drift = fused_drift_.kernel();
  // Each thread finishes the particles its pair ranges list first, whose sums it holds.
  for (std::size_t range = me; range < ranges_.ranges(); range += team)
    for (std::size_t i = ranges_.particle_begin(range), end = ranges_.particle_end(range); i < end;
         ++i)
      loop.particle(i);
  if (loop.next_drift) fused_drift_.put(me, DriftResult{loop.disp2, loop.moved_finite});
  return loop.thread_finite;
}

}  // namespace densa::engine
