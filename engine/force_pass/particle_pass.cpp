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

}  // namespace

// One function (~120 lines) on purpose: as a local object with force-inlined steps, as the pair
// pass's PairLoop, it took the contact-only model 0.979 of its speed (1 thread, N = 10^3,
// `bench/compare_builds.sh -r 8 OLD NEW contact`): its per-class constants and sums then live in
// memory that the stores of the forces may alias, not in registers.
bool ForceCompute::particle_pass(ParticleStore& p, const PairList& pairs, const LeesEdwardsBox& box,
                                 const Activity& activity, double time, double half_kick,
                                 bool detail, std::size_t me, std::size_t team,
                                 bool take_next_drift) {
  const PairSum* sum = pair_forces_.sum.data();
  const std::uint32_t* start = pairs.incident_start().data();
  const std::uint32_t* incident = pairs.incident().data();
  const bool active_on = activity.on_at(time);
  const double fa = activity.force();
  const double runs = activity.runs_since_start(time);
  const Vec3 mean_direction = activity.mean_direction();
  const Vec3 vorticity = box.flow_vorticity();
  const std::size_t n = p.size();
  PairSum* particle_sum = particle_sum_.data();
  const std::uint8_t* particle_cut = ranges_.particle_cuts();
  const std::uint32_t* records_start = ranges_.records_from();
  const bool prefetch_records = prefetch_.records();
  // The pass's own fields are asked for at the size where the pair pass asks for the
  // partners' (the per-particle fields overflow L2).
  const bool prefetch_fields = prefetch_.partners();
  const Vec3* velocity = p.velocity.data();
  const Vec3* omega = p.omega.data();
  const Vec3* position = p.position.data();
  const TumbleClock* tumble = p.tumble.data();
  // Per size class (SizeClasses): the radius, the drag coefficients and the kicks' factors.
  const std::int32_t* type = p.type.data();
  double radius_of[2], drag_of[2], rotational_drag_of[2], kick_of[2], spin_kick_of[2];
  for (int c = 0; c < 2; ++c) {
    radius_of[c] = classes_.radius[c];
    drag_of[c] = stokes_drag_coefficient(viscosity_, classes_.radius[c]);
    rotational_drag_of[c] = rotational_drag_coefficient(viscosity_, classes_.radius[c]);
    kick_of[c] = half_kick / classes_.mass[c];
    spin_kick_of[c] = half_kick / classes_.inertia[c];
  }
  // The next step's opening half kick and drift, inside a batch of steps (FusedDrift): a local
  // copy, whose fields stay in registers.
  const bool next_drift = take_next_drift && fused_drift_.armed();
  DriftKernel drift;
  if (next_drift) drift = fused_drift_.kernel();
  double disp2 = 0.0;
  bool moved_finite = true;
  // Each thread finishes the particles its pair ranges list first, whose sums it holds.
  bool thread_finite = true;
  for (std::size_t range = me; range < ranges_.ranges(); range += team)
    for (std::size_t i = ranges_.particle_begin(range), end = ranges_.particle_end(range); i < end;
         ++i) {
      Vec3 f{}, t{};
      if (prefetch_fields && i + kFieldsAhead < n) {
        const std::size_t ahead = i + kFieldsAhead;
        prefetch_particle_lines(ahead, particle_sum, velocity, omega, position,
                                active_on ? &tumble[ahead] : nullptr);
      }
      std::uint32_t records_from = start[i + 1];  // no records
      if (detail) {
        records_from = start[i];
        if (prefetch_records && i + kRecordPrefetchAhead < n)
          prefetch_pair_records(start[i + kRecordPrefetchAhead],
                                start[i + kRecordPrefetchAhead + 1], incident, sum);
      } else {
        // Added up in the pair pass, in pair order (for a cut particle, its home range's
        // pairs, the first terms); cleared for the next evaluation.
        f = particle_sum[i].force;
        t = particle_sum[i].torque_unit;
        particle_sum[i] = PairSum{};
        if (particle_cut && particle_cut[i]) records_from = records_start[i];
        // Records another thread wrote come from its cache, a round trip between cores each:
        // asked for a few particles ahead (docs/performance.md, "Two threads").
        const std::size_t ahead = i + kRemoteRecordsAhead;
        if (particle_cut && ahead < n && (particle_cut[ahead] & kRecordsElsewhere))
          prefetch_pair_records(records_start[ahead], start[ahead + 1], incident, sum);
        // The closing kick's stores and the sum's clearing wait for the lines the other thread
        // holds (the particles near the seams of the pair list), unless they are asked for
        // first, for writing.
        if (particle_cut && i + kSharedLinesAhead < n)
          prefetch_shared_lines(i + kSharedLinesAhead, velocity, omega, particle_sum);
      }
      // Then the records, in pair order: the same sum.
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
      const int cls = type[i] & 1;
      t *= radius_of[cls];
      // Stokes drag F = 6 pi eta a (U(r) - u), T = 8 pi eta a^3 (Omega - w) (docs/model.md,
      // "Forces").
      f += drag_of[cls] * (box.flow_velocity(p.position[i]) - p.velocity[i]);
      t += rotational_drag_of[cls] * (vorticity - p.omega[i]);
      // Activity F_a (e_i - <e>), <e> = 0 unless the net active force is zeroed (docs/model.md,
      // "Activity"); a tumble keeps the particle's unwrapped position as its run's origin.
      if (active_on && p.active[i])
        f += fa * (activity.run_direction(p.id[i], runs, p.tumble[i], p.run_origin[i], [&] {
               return box.unwrap(p.position[i], p.image[i]);
             }) - mean_direction);
      f += p.external_force[i];
      p.force[i] = f;
      p.torque[i] = t;
      const bool force_finite = std::isfinite(f.x + f.y + f.z + t.x + t.y + t.z);
      thread_finite &= force_finite;
      // Closing half kick of velocity Verlet (docs/model.md, "Dynamics"), with f and t at hand.
      // (A particle whose force is not a number stays where the step leaves it, for the health
      // check's diagnostic.)
      if (next_drift && force_finite) {
        // And the next step's opening half kick and drift, from the kicked velocity and spin in
        // registers. The positions the other thread read near the seams are asked back for
        // writing, as the drift does (engine/force_pass/drift.cpp).
        if (particle_cut && i + kSharedLinesAhead < n)
          prefetch_for_write(&p.position[i + kSharedLinesAhead]);
        drift.take(i, p.velocity[i] + kick_of[cls] * f, p.omega[i] + spin_kick_of[cls] * t, f, t,
                   disp2, moved_finite);
      } else if (half_kick > 0.0) {
        p.velocity[i] += kick_of[cls] * f;
        p.omega[i] += spin_kick_of[cls] * t;
      }
    }
  if (next_drift) fused_drift_.put(me, DriftResult{disp2, moved_finite});
  return thread_finite;
}

}  // namespace densa::engine
