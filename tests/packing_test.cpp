// The initial packing (SPEC §1 "Initial state"): the volume fraction, bidispersity, overlaps and
// the refusal of impossible volume fractions.
#include <gtest/gtest.h>

#include "engine/errors.hpp"
#include "engine/packing.hpp"
#include "engine/pair_list.hpp"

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
