// The default time step and its stability limit (docs/model.md, "Dynamics";
// engine/state/time_step.hpp).
#include <gtest/gtest.h>

#include "engine/errors.hpp"
#include "engine/simulation.hpp"
#include "engine/state/time_step.hpp"

namespace densa {
namespace {

TEST(TimeStep, PaperParametersGiveTheMeasuredStableStep) {
  engine::Parameters p;
  const auto t = engine::time_scales(p);
  EXPECT_NEAR(t.contact, 0.0455, 5e-4);  // pi sqrt(m_eff/k_n), two small spheres
  EXPECT_NEAR(engine::default_time_step(p), 2.0e-3, 2e-5);
  EXPECT_GT(engine::stable_time_step_limit(p), engine::default_time_step(p));
}

TEST(TimeStep, StifferContactsGiveASmallerStep) {
  engine::Parameters p;
  p.contact.kn = 1e6;
  EXPECT_NEAR(engine::default_time_step(p), 0.45 * engine::time_scales(p).contact / 10, 1e-12);
}

TEST(TimeStep, StepBeyondTheLimitIsRefusedUnlessForced) {
  engine::Parameters p;
  p.run.dt = 0.02;
  EXPECT_THROW(engine::Simulation::validate(p), InputError);
  p.run.force = true;
  EXPECT_NO_THROW(engine::Simulation::validate(p));
}

TEST(TimeStep, NoLubricationUsesContactAndDragOnly) {
  engine::Parameters p;
  p.lubrication.enabled = false;
  const auto t = engine::time_scales(p);
  EXPECT_GT(t.lubrication, 1e100);
  EXPECT_NEAR(engine::default_time_step(p), 0.45 * t.contact / 10, 1e-12);
}

}  // namespace
}  // namespace densa
