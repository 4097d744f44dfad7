// Pose helpers of the planner, against values worked out by hand.
#include "yamabico_leg/planner/pose2.h"

#include <gtest/gtest.h>

#include <cmath>

namespace yamabico_leg {
namespace planner {
namespace {

TEST(Pose2, WrapAngleIntoMinusPiPi) {
  EXPECT_DOUBLE_EQ(wrapAngle(0.5), 0.5);
  EXPECT_NEAR(wrapAngle(0.5 + 4.0 * M_PI), 0.5, 1e-12);
  EXPECT_NEAR(wrapAngle(-0.5 - 6.0 * M_PI), -0.5, 1e-12);
  EXPECT_DOUBLE_EQ(wrapAngle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(wrapAngle(-M_PI), M_PI);  // the half turn is +pi
  EXPECT_NEAR(wrapAngle(1.5 * M_PI), -0.5 * M_PI, 1e-12);
}

TEST(Pose2, RelativeAndComposeAreInverse) {
  // Frame at (1, 2) heading pi/2: the point (1, 5) is 3 m ahead of it; heading pi is +pi/2.
  const Pose2 frame{1.0, 2.0, M_PI / 2};
  const Pose2 local = relativePose(frame, Pose2{1.0, 5.0, M_PI});
  EXPECT_NEAR(local.x, 3.0, 1e-12);
  EXPECT_NEAR(local.y, 0.0, 1e-12);
  EXPECT_NEAR(local.theta, M_PI / 2, 1e-12);
  // (0, 1) in the frame is 1 m to its left: (0, 2) in the world.
  const Pose2 world = composePose(frame, Pose2{0.0, 1.0, 0.25});
  EXPECT_NEAR(world.x, 0.0, 1e-12);
  EXPECT_NEAR(world.y, 2.0, 1e-12);
  EXPECT_NEAR(world.theta, M_PI / 2 + 0.25, 1e-12);
  const Pose2 back = composePose(frame, relativePose(frame, Pose2{-4.0, 7.0, 3.0}));
  EXPECT_NEAR(back.x, -4.0, 1e-12);
  EXPECT_NEAR(back.y, 7.0, 1e-12);
  EXPECT_NEAR(back.theta, 3.0, 1e-12);
}

}  // namespace
}  // namespace planner
}  // namespace yamabico_leg
