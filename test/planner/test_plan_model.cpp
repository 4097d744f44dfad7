// The planner's model run: a text through the core on the ideal simulator, from rest at the
// origin. Expected values by hand (default leg: acceleration a = 0.5 m/s^2, tread 0.36 m).
#include "yamabico_leg/planner/plan_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace yamabico_leg {
namespace planner {
namespace {

TEST(PlanModel, StraightAndStopRestsAtTheTarget) {
  // gostraight in 0.3 until SSO = 1 and stop: ramp 0.6 s (0.09 m), cruise (1 - 0.18) / 0.3 s,
  // brake 0.6 s: rest at (1, 0, 0) after 0.6 + 2.7333... + 0.6 = 3.9333... s.
  const ModelRun run =
      runPlanModel("gostraight in 0.3 until SSO = 1 and stop", core::LegParameters(), 0.5, 60.0);
  ASSERT_TRUE(run.ok) << run.error;
  EXPECT_NEAR(run.rest.x, 1.0, 1e-9);
  EXPECT_NEAR(run.rest.y, 0.0, 1e-12);
  EXPECT_NEAR(run.rest.theta, 0.0, 1e-12);
  ASSERT_EQ(run.ends.size(), 1u);
  EXPECT_NEAR(run.ends[0].sso, 1.0, 1e-9);
  EXPECT_NEAR(run.duration, 1.2 + 0.82 / 0.3, 1e-4);
}

TEST(PlanModel, TheControlPeriodDoesNotChangeThePath) {
  // A turn from rest is an arc of radius 0.5 (both wheels accelerate in proportion); the
  // straight's transient bends it on (a trochoid). The same text at 100 Hz and at 2 Hz.
  const char* text =
      "turn with 0.5 in 0.3 until DDO = 1\ngostraight in 0.3 until SSO = 2\n"
      "turn with -0.5 in 0.3 until DDO = -1 and stop";
  const ModelRun fine = runPlanModel(text, core::LegParameters(), 0.01, 60.0);
  const ModelRun coarse = runPlanModel(text, core::LegParameters(), 0.5, 60.0);
  ASSERT_TRUE(fine.ok && coarse.ok);
  EXPECT_NEAR(fine.rest.x, coarse.rest.x, 1e-9);
  EXPECT_NEAR(fine.rest.y, coarse.rest.y, 1e-9);
  EXPECT_NEAR(fine.rest.theta, coarse.rest.theta, 1e-9);
  // The first turn ends on its arc: (r sin 1, r (1 - cos 1)).
  ASSERT_EQ(coarse.ends.size(), 3u);
  EXPECT_NEAR(coarse.ends[0].xx, 0.5 * std::sin(1.0), 1e-9);
  EXPECT_NEAR(coarse.ends[0].yy, 0.5 * (1.0 - std::cos(1.0)), 1e-9);
}

TEST(PlanModel, RejectedAndEndlessTextsSayWhy) {
  ModelRun run = runPlanModel("gostraight in", core::LegParameters(), 0.5, 60.0);
  EXPECT_FALSE(run.ok);
  EXPECT_EQ(run.error.rfind("the leg rejected the plan: ", 0), 0u) << run.error;
  run = runPlanModel("gostraight in 0.3", core::LegParameters(), 0.5, 10.0);
  EXPECT_FALSE(run.ok);
  EXPECT_EQ(run.error, "the model run did not come to rest within 10 s");
  core::LegParameters bad;
  bad.acceleration = 0.0;
  run = runPlanModel("gostraight in 0.3 until SSO = 1 and stop", bad, 0.5, 10.0);
  EXPECT_FALSE(run.ok);
  EXPECT_EQ(run.error.rfind("the model could not run: ", 0), 0u) << run.error;
}

}  // namespace
}  // namespace planner
}  // namespace yamabico_leg
