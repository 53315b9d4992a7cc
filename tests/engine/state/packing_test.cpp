// The initial packing (docs/model.md, "Dynamics"): the volume fraction, bidispersity, overlaps
// within the promised 1e-3 a' up to the densest accepted volume fraction, and the refusal of
// denser ones and of packings that jam.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdint>
#include <string>

#include "engine/errors.hpp"
#include "engine/neighbors/pair_list.hpp"
#include "engine/state/packing.hpp"

namespace densa {
namespace {

double max_overlap(const engine::ParticleStore& p, double L) {
  engine::LeesEdwardsBox box(L, 0.0);
  engine::PairList list;
  list.build(p, box, engine::PairCutoff{0.0, 0.1}, 1.4);
  double worst = 0.0;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const auto i = list.first()[k], j = list.second()[k];
    const double d = norm(box.minimum_image(p.position[i], p.position[j]).r);
    worst = std::max(worst, (p.radius[i] + p.radius[j] - d) / std::min(p.radius[i], p.radius[j]));
  }
  return worst;
}

TEST(Packing, ReachesTheVolumeFractionWithoutOverlaps) {
  for (double phi : {0.3, 0.56, 0.62}) {
    engine::SystemParams s;
    s.n = 800;
    s.phi = phi;
    engine::ParticleStore p;
    const auto r = engine::make_packing(s, p, 1e-3);
    double vol = 0.0;
    int small = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      vol += 4.0 / 3.0 * M_PI * std::pow(p.radius[i], 3);
      small += p.radius[i] == 1.0;
      ASSERT_GE(p.position[i].x, 0.0);
      ASSERT_LT(p.position[i].x, r.box_length);
    }
    EXPECT_NEAR(vol / std::pow(r.box_length, 3), phi, 1e-12);
    EXPECT_EQ(small, 400);
    EXPECT_LT(max_overlap(p, r.box_length), 1.01e-3) << "phi " << phi;
  }
}

// One thread for the packings near jamming (thousands of FIRE iterations, each with three
// parallel loops): the packing is the same for any thread count, and on a loaded 2-core machine
// a team of two took 101 s where one thread took 1.4 s (JammedPackingIsRefusedWithItsOverlap).
struct OneThread {
  int before = omp_get_max_threads();
  OneThread() { omp_set_num_threads(1); }
  ~OneThread() { omp_set_num_threads(before); }
  OneThread(const OneThread&) = delete;
  OneThread& operator=(const OneThread&) = delete;
};

// docs/model.md promises every run starts with overlaps <= 1e-3 a': at the densest accepted
// volume fraction too (the radii are full size only after the packer's last check).
TEST(Packing, DensestAcceptedPhiStartsWithinThePromisedOverlap) {
  const OneThread one;
  for (const std::int64_t n : {500, 1000}) {
    engine::SystemParams s;
    s.n = n;
    s.phi = engine::max_packing_phi;
    engine::ParticleStore p;
    const auto r = engine::make_packing(s, p);
    EXPECT_LE(r.max_overlap, 1e-3) << "N " << n;
    EXPECT_LE(max_overlap(p, r.box_length), 1e-3 * (1.0 + 1e-9)) << "N " << n;
  }
}

// A packing that jams above the tolerance is refused with its overlap, not started from:
// N = 500, phi = 0.64, seed 4 jams at 3.2e-3 a' (bench/packing_limit.sh).
TEST(Packing, JammedPackingIsRefusedWithItsOverlap) {
  const OneThread one;
  engine::SystemParams s;
  s.n = 500;
  s.phi = 0.64;
  s.seed = 4;
  engine::ParticleStore p;
  try {
    engine::make_packing(s, p);
    ADD_FAILURE() << "a jammed packing was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("system.phi = 0.64"), std::string::npos) << m;
    EXPECT_NE(m.find("system.seed = 4"), std::string::npos) << m;
    EXPECT_NE(m.find("jammed with overlaps of 0.0032 a'"), std::string::npos) << m;
  }
}

TEST(Packing, AboveTheDensestPackingPhiIsRefusedNamingIt) {
  for (const double phi : {0.645, 0.65, 0.66}) {
    engine::SystemParams s;
    s.n = 500;
    s.phi = phi;
    engine::ParticleStore p;
    try {
      engine::make_packing(s, p);
      ADD_FAILURE() << "phi " << phi << " accepted";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("system.phi"), std::string::npos) << m;
      EXPECT_NE(m.find("above 0.64,"), std::string::npos) << m;
    }
  }
}

TEST(Packing, RefusesVolumeFractionsAboveClosePacking) {
  engine::SystemParams s;
  s.n = 200;
  s.phi = 0.75;
  engine::ParticleStore p;
  EXPECT_THROW(engine::make_packing(s, p), InputError);
  s.phi = 0.70;
  EXPECT_THROW(engine::make_packing(s, p), InputError);
}

}  // namespace
}  // namespace densa
