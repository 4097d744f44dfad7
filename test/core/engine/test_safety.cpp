// The safety unit (doc/contract.md 7.1, 7.2): the Twist's targets and checks, the two deadlines
// and the mode. Expected values by hand.
#include "yamabico_leg/core/engine/safety.h"

#include <gtest/gtest.h>

#include <limits>

namespace yamabico_leg {
namespace core {
namespace engine {
namespace {

// tread 0.36: rts = v + 0.18 w, lts = v - 0.18 w.
TEST(Safety, VelocityTargetsByHand) {
  LegParameters p;
  WheelTargets t = velocityTargets(0.2, 0.5, p);
  EXPECT_DOUBLE_EQ(t.right, 0.29);
  EXPECT_DOUBLE_EQ(t.left, 0.11);
  EXPECT_FALSE(t.limited);
  t = velocityTargets(0.0, -2.0, p);  // turning right on the spot: rts = -0.36, lts = 0.36
  EXPECT_DOUBLE_EQ(t.right, -0.36);
  EXPECT_DOUBLE_EQ(t.left, 0.36);
  // 1 + 0.18 * 2 = 1.36 > max_wheel_speed 1: both scaled by 1 / 1.36.
  t = velocityTargets(1.0, 2.0, p);
  EXPECT_TRUE(t.limited);
  EXPECT_DOUBLE_EQ(t.right, 1.0);
  EXPECT_DOUBLE_EQ(t.left, 0.64 / 1.36);
  EXPECT_DOUBLE_EQ(t.factor, 1.0 / 1.36);
}

TEST(Safety, NonFiniteAndIgnoredFields) {
  Twist t;
  EXPECT_FALSE(nonFiniteTwistField(t));
  EXPECT_TRUE(ignoredTwistFields(t).empty());
  t.linear[1] = 0.1;
  t.angular[0] = -1.0;
  EXPECT_EQ(ignoredTwistFields(t), (std::vector<std::string>{"linear.y", "angular.x"}));
  t.angular[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(nonFiniteTwistField(t).value_or(""), "angular.z");
  t.linear[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(nonFiniteTwistField(t).value_or(""), "linear.z");  // the first in order
}

TEST(Safety, Deadlines) {
  LegParameters p;  // cmd_vel_timeout 0.5, brain_timeout 0 (off)
  Safety s;
  EXPECT_EQ(s.cmdVelDeadline(p), Safety::kNever);  // not in velocity mode
  s.twist(1.25);
  EXPECT_DOUBLE_EQ(s.cmdVelDeadline(p), 1.75);
  p.cmd_vel_timeout = -1.0;
  EXPECT_EQ(s.cmdVelDeadline(p), Safety::kNever);  // <= 0 disables
  EXPECT_EQ(s.brainDeadline(p), Safety::kNever);
  p.brain_timeout = 0.25;
  s.activity(2.0);
  s.activity(1.0);  // older input does not move it back
  EXPECT_DOUBLE_EQ(s.brainDeadline(p), 2.25);
  s.beginStop();
  EXPECT_EQ(s.brainDeadline(p), Safety::kNever);  // a stop already brakes
  EXPECT_FALSE(s.velocity());
  s.commandStarted();
  EXPECT_DOUBLE_EQ(s.brainDeadline(p), 2.25);
  s.setLocked(true);
  EXPECT_EQ(s.brainDeadline(p), Safety::kNever);
}

TEST(Safety, ModePrecedence) {
  TransientProfiler profiler(0.5, TransientMode::kSynchronized);
  profiler.reset(0.0, 0.0);
  Safety s;
  EXPECT_EQ(s.mode(false, profiler), LegMode::kIdle);
  EXPECT_EQ(s.mode(true, profiler), LegMode::kSequence);
  s.twist(0.0);
  EXPECT_EQ(s.mode(false, profiler), LegMode::kVelocity);
  profiler.reset(0.2, 0.1);
  s.beginStop();
  EXPECT_EQ(s.mode(false, profiler), LegMode::kStopping);
  profiler.reset(0.0, 0.0);
  EXPECT_EQ(s.mode(false, profiler), LegMode::kIdle);  // at rest: the stop is over
  s.setLocked(true);
  EXPECT_EQ(s.mode(true, profiler), LegMode::kLocked);
  EXPECT_TRUE(moving([] {
    TransientProfiler p(0.5, TransientMode::kSynchronized);
    p.reset(0.0, 0.0);
    p.setTargets(0.1, 0.0);
    return p;
  }()));
}

}  // namespace
}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
