// Unit tests of the executing motion: latches per operation, wheel targets (paper 2.2.1 (1)-(3))
// scaled to max_wheel_speed, conditions armed on the side of their start value, `and stop`.
// Expected values by hand: turn with 0.5 in 0.3, half tread 0.18: right 0.68 / 0.5 * 0.3 = 0.408,
// left 0.32 / 0.5 * 0.3 = 0.192.
#include "yamabico_leg/core/engine/motion.h"

#include <gtest/gtest.h>

namespace yamabico_leg {
namespace core {
namespace engine {
namespace {

TerminatingCondition until(Variable v, double k) {
  TerminatingCondition c;
  c.variable = v;
  c.value = k;
  return c;
}

QueuedCommand queued(uint32_t id, Operation op, double speed, double radius = 0.0) {
  QueuedCommand q;
  q.id = id;
  q.command.operation = op;
  q.command.speed = speed;
  q.command.radius = radius;
  q.command.tag = "t" + std::to_string(id);
  return q;
}

class MotionTest : public ::testing::Test {
 protected:
  LegParameters params_;
  TransientProfiler profiler_{params_.acceleration, params_.transient};
  ExecutingMotion motion_;
  PathState pose_{1.0, 2.0, 0.5, 3.0};
};

TEST_F(MotionTest, IdleAtFirst) {
  EXPECT_EQ(motion_.id(), 0u);
  EXPECT_FALSE(motion_.executing());
  EXPECT_FALSE(motion_.spin());
}

TEST_F(MotionTest, TurnTargetsAndLatches) {
  const std::string note = motion_.start(queued(4, Operation::kTurn, 0.3, 0.5), pose_,
                                         CoordinateBase{}, &profiler_, params_, false);
  EXPECT_EQ(note, "");
  EXPECT_EQ(motion_.id(), 4u);
  EXPECT_EQ(motion_.tag(), "t4");
  EXPECT_NEAR(profiler_.rightTarget(), 0.408, 1e-15);
  EXPECT_NEAR(profiler_.leftTarget(), 0.192, 1e-15);
  EXPECT_EQ(motion_.latch().x0, 1.0);
  EXPECT_EQ(motion_.latch().y0, 2.0);
  EXPECT_EQ(motion_.latch().d0, 0.5);
  EXPECT_EQ(motion_.latch().s0, 3.0);
}

TEST_F(MotionTest, SpinLatchesOnlyTheHeadingAndGostraightNotIt) {
  motion_.start(queued(1, Operation::kSpin, 0.2), pose_, CoordinateBase{}, &profiler_, params_,
                false);
  EXPECT_TRUE(motion_.spin());
  EXPECT_EQ(profiler_.rightTarget(), 0.2);
  EXPECT_EQ(profiler_.leftTarget(), -0.2);
  EXPECT_EQ(motion_.latch().d0, 0.5);
  EXPECT_EQ(motion_.latch().s0, 0.0);
  const PathState later{5.0, 6.0, 7.0, 8.0};
  motion_.start(queued(2, Operation::kGoStraight, 0.2), later, CoordinateBase{}, &profiler_,
                params_, false);
  EXPECT_EQ(motion_.latch().d0, 0.5);  // kept from the spin
  EXPECT_EQ(motion_.latch().x0, 5.0);
  EXPECT_EQ(motion_.latch().s0, 8.0);
}

TEST_F(MotionTest, TargetsScaledByOneFactorWithANote) {
  // turn with 0.5 in 1.5: 2.04 and 0.96 m/s, scaled by 1 / 2.04 to 1 and 0.96 / 2.04.
  const std::string note = motion_.start(queued(1, Operation::kTurn, 1.5, 0.5), pose_,
                                         CoordinateBase{}, &profiler_, params_, false);
  EXPECT_NEAR(profiler_.rightTarget(), 1.0, 1e-15);
  EXPECT_NEAR(profiler_.leftTarget(), 0.96 / 2.04, 1e-15);
  EXPECT_EQ(note,
            "speed limited: wheel targets 2.04, 0.96 m/s scaled by 0.490196 to max_wheel_speed 1 "
            "m/s");
  const WheelTargets t =
      wheelTargetSpeeds(queued(1, Operation::kTurn, 1.5, 0.5).command, 0.18, 1.0);
  EXPECT_TRUE(t.limited);
  EXPECT_NEAR(t.factor, 1.0 / 2.04, 1e-15);
  EXPECT_NEAR(t.requested_left, 0.96, 1e-15);
}

TEST_F(MotionTest, ConditionsArmedOnTheSideOfTheirStartValue) {
  QueuedCommand q = queued(1, Operation::kGoStraight, 0.4);
  q.command.until = {until(Variable::kSSO, 1.0), until(Variable::kSS, 2.0),
                     until(Variable::kSSO, 0.0)};
  motion_.start(q, pose_, CoordinateBase{}, &profiler_, params_, false);
  ASSERT_EQ(motion_.armed().size(), 3u);
  EXPECT_EQ(motion_.armed()[0].side, +1);  // SSO 0 -> 1
  EXPECT_EQ(motion_.armed()[1].side, -1);  // SS 3 -> 2
  EXPECT_EQ(motion_.armed()[2].side, 0);   // SSO already 0
  const ConditionModel model(profiler_.piece(), pose_, profiler_.constantSpeed(), params_,
                             CoordinateBase{});
  EXPECT_EQ(motion_.satisfiedNow(model), std::optional<std::size_t>(2));
}

TEST_F(MotionTest, FirstReachedIsTheEarliest) {
  // Cruising at 0.4 m/s (after a reset): SSO = 1 at 2.5 s, SSO = 0.4 at 1 s.
  profiler_.reset(0.4, 0.4);
  QueuedCommand q = queued(1, Operation::kGoStraight, 0.4);
  q.command.until = {until(Variable::kSSO, 1.0), until(Variable::kSSO, 0.4)};
  motion_.start(q, pose_, CoordinateBase{}, &profiler_, params_, false);
  const ConditionModel model(profiler_.piece(), pose_, profiler_.constantSpeed(), params_,
                             CoordinateBase{});
  const std::optional<ExecutingMotion::Reached> r = motion_.firstReached(model, 10.0);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->index, 1u);
  EXPECT_NEAR(r->time, 1.0, 1e-12);
  EXPECT_FALSE(motion_.firstReached(model, 0.5));
}

TEST_F(MotionTest, AndStopBrakesOnceAndIsDoneAtRest) {
  profiler_.reset(0.4, 0.4);
  QueuedCommand q = queued(1, Operation::kGoStraight, 0.4);
  q.command.until = {until(Variable::kSSO, 1.0)};
  q.command.stop = true;
  motion_.start(q, pose_, CoordinateBase{}, &profiler_, params_, false);
  const ConditionModel model(profiler_.piece(), pose_, profiler_.constantSpeed(), params_,
                             CoordinateBase{});
  // 1 - 0.4 t = 0.4^2 / (2 * 0.5): t = 2.1 s.
  const std::optional<double> t = motion_.brakeInstant(model, 5.0);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 2.1, 1e-9);
  motion_.beginBrake(&profiler_);
  EXPECT_EQ(profiler_.rightTarget(), 0.0);
  EXPECT_FALSE(motion_.brakeInstant(model, 5.0));
  EXPECT_FALSE(motion_.brakeDone(profiler_));
  profiler_.advance(profiler_.timeToBreakpoint());
  EXPECT_TRUE(motion_.brakeDone(profiler_));
  // While braking the stop condition is not located as a termination.
  EXPECT_FALSE(motion_.firstReached(model, 100.0));
}

TEST_F(MotionTest, LatchRollbackAndShift) {
  motion_.start(queued(1, Operation::kGoStraight, 0.4), pose_, CoordinateBase{}, &profiler_,
                params_, false);
  motion_.markTick();
  motion_.start(queued(2, Operation::kGoStraight, 0.4), PathState{9, 9, 9, 9}, CoordinateBase{},
                &profiler_, params_, false);
  motion_.shiftLatch(&Latch::x0, 1.0);
  EXPECT_EQ(motion_.latch().x0, 10.0);
  motion_.rollback();
  EXPECT_EQ(motion_.latch().x0, 2.0);  // 1 at the tick, shifted by 1
  EXPECT_EQ(motion_.latch().s0, 3.0);
  motion_.idle(&profiler_);
  EXPECT_FALSE(motion_.executing());
  EXPECT_EQ(profiler_.rightTarget(), 0.0);
}

}  // namespace
}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
