// LegEngine::reconfigure (doc/contract.md 7.3, runtime settings): the motion limits apply from
// the next transient that starts, the transient under way keeps its own acceleration; an invalid
// value is refused and nothing changes. On the ideal kinematic simulator; expected values by
// hand from the closed-form kinematics in the comments.
//
// Default parameters: max_wheel_speed 1 m/s, acceleration 0.5 m/s^2, synchronized, tread 0.36 m
// (tread / 2 = 0.18 m), 100 Hz (ticks at k / 100 s). A reconfigure() takes effect at the next
// tick.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "yamabico_leg/core/kinematic_simulator.h"
#include "yamabico_leg/core/leg_engine.h"

namespace yamabico_leg {
namespace core {
namespace {

using Kind = Reply::Kind;
constexpr double kTight = 1e-9;  // speeds on a ramp started at a tick: exact to rounding
constexpr double kEvent = 1e-6;  // speeds on a ramp started at a located event

class ReconfigureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sim_ = std::make_unique<KinematicSimulator>(params_.tread, params_.wheel_radius,
                                                SimulatorOptions{});
    engine_ = std::make_unique<LegEngine>(params_, sim_.get());
  }
  double nextTick() const { return static_cast<double>(k_) / params_.control_rate; }
  void tickTo(double t) {
    while (nextTick() <= t + 1e-12) {
      engine_->tick(nextTick());
      ++k_;
      for (Reply& r : engine_->takeReplies()) replies_.push_back(std::move(r));
    }
  }
  void exec(const std::string& text) {
    const ExecuteResult r = engine_->execute(text);
    ASSERT_TRUE(r.success) << r.message;
  }
  std::vector<Reply> all(Kind kind) const {
    std::vector<Reply> out;
    for (const Reply& r : replies_) {
      if (r.kind == kind) out.push_back(r);
    }
    return out;
  }
  double vr() const { return engine_->status().vr; }
  double vl() const { return engine_->status().vl; }

  LegParameters params_;
  std::unique_ptr<KinematicSimulator> sim_;
  std::unique_ptr<LegEngine> engine_;
  int k_ = 0;
  std::vector<Reply> replies_;
};

// Command 1 from rest at t = 0: vr(t) = 0.5 t to 0.5 m/s at t = 1 (SSO 0.25 there), then
// 0.5 m/s: SSO = 2 at 1 + 1.75 / 0.5 = 4.5 s. acceleration 0.25 from the tick at 0.31: the ramp
// under way keeps 0.5 m/s^2 (vr(0.6) = 0.3, vr(0.9) = 0.45). Command 2 starts at 4.5 s with the
// new acceleration: 0.5 -> 0.2 at 0.25 m/s^2, v(4.5 + d) = 0.5 - 0.25 d until 4.5 + 1.2 = 5.7 s
// (the old acceleration would reach 0.2 at 5.1 s).
TEST_F(ReconfigureTest, TheTransientUnderWayKeepsItsAccelerationTheNextOneUsesTheNew) {
  exec("gostraight in 0.5 until SSO = 2; gostraight in 0.2 until SSO = 0.5");
  tickTo(0.30);
  EXPECT_NEAR(vr(), 0.15, kTight);
  LegParameters next = params_;
  next.acceleration = 0.25;
  const ExecuteResult r = engine_->reconfigure(next);
  ASSERT_TRUE(r.success) << r.message;
  tickTo(0.60);
  EXPECT_NEAR(vr(), 0.30, kTight);
  EXPECT_NEAR(vl(), 0.30, kTight);
  EXPECT_DOUBLE_EQ(engine_->parameters().acceleration, 0.25);
  tickTo(0.90);
  EXPECT_NEAR(vr(), 0.45, kTight);
  tickTo(1.50);
  EXPECT_NEAR(vr(), 0.50, kTight);
  tickTo(4.40);
  EXPECT_NEAR(vr(), 0.50, kTight);
  tickTo(4.80);
  EXPECT_NEAR(vr(), 0.5 - 0.25 * 0.3, kEvent);
  tickTo(5.10);
  EXPECT_NEAR(vr(), 0.5 - 0.25 * 0.6, kEvent);
  EXPECT_NEAR(vl(), 0.5 - 0.25 * 0.6, kEvent);
  tickTo(5.80);
  EXPECT_NEAR(vr(), 0.2, kEvent);
  const std::vector<Reply> started = all(Kind::kStarted);
  ASSERT_EQ(started.size(), 2u);
  EXPECT_NEAR(started[1].time, 4.5, kEvent);
}

// Command 1: 0 -> 0.8 m/s in 1.6 s (SSO 0.64), the rest 0.36 m at 0.8: ends at 2.05 s.
// max_wheel_speed 0.5 from the tick at 1.81: command 1 keeps 0.8 (its targets were set when it
// started); command 2's target 0.8 is limited to 0.5: 0.8 -> 0.5 at 0.5 m/s^2 in 0.6 s, from
// 2.05 to 2.65 s (SSO 0.39 there), then 0.5 m/s to SSO = 1 at 2.65 + 0.61 / 0.5 = 3.87 s.
TEST_F(ReconfigureTest, MaxWheelSpeedAppliesToTheNextCommandsTargets) {
  exec("gostraight in 0.8 until SSO = 1; gostraight in 0.8 until SSO = 1");
  tickTo(1.80);
  LegParameters next = params_;
  next.max_wheel_speed = 0.5;
  ASSERT_TRUE(engine_->reconfigure(next).success);
  tickTo(2.00);
  EXPECT_NEAR(vr(), 0.8, kTight);
  tickTo(2.35);
  EXPECT_NEAR(vr(), 0.8 - 0.5 * 0.3, kEvent);
  tickTo(3.00);
  EXPECT_NEAR(vr(), 0.5, kEvent);
  EXPECT_NEAR(vl(), 0.5, kEvent);
  tickTo(4.00);
  const std::vector<Reply> terminated = all(Kind::kTerminated);
  ASSERT_EQ(terminated.size(), 2u);
  EXPECT_NEAR(terminated[0].time, 2.05, kEvent);
  EXPECT_NEAR(terminated[1].time, 3.87, kEvent);
  EXPECT_NE(all(Kind::kStarted).at(1).detail.find("max_wheel_speed"), std::string::npos)
      << all(Kind::kStarted).at(1).detail;
}

// A Twist v = 0.2, w = 0.5 from rest: rts = 0.29, lts = 0.11 m/s. Independent (reconfigured
// before it): each wheel at 0.5 m/s^2, the left arrives at 0.22 s: vl(0.1) = 0.05 (synchronized
// it would be 0.11 / 0.58 * 0.1 = 0.019).
TEST_F(ReconfigureTest, TransientModeAppliesToTheNextTransient) {
  tickTo(0.0);
  LegParameters next = params_;
  next.transient = TransientMode::kIndependent;
  next.cmd_vel_timeout = 0.0;  // off
  ASSERT_TRUE(engine_->reconfigure(next).success);
  tickTo(0.01);
  Twist twist;
  twist.linear[0] = 0.2;
  twist.angular[2] = 0.5;
  ASSERT_EQ(engine_->velocity(twist, 0.01).outcome, TwistResult::Outcome::kApplied);
  tickTo(0.11);
  EXPECT_NEAR(vr(), 0.05, kTight);
  EXPECT_NEAR(vl(), 0.05, kTight);
  tickTo(0.40);
  EXPECT_NEAR(vr(), 0.5 * 0.39, kTight);
  EXPECT_NEAR(vl(), 0.11, kTight);
  tickTo(2.0);  // cmd_vel_timeout 0: no timeout
  EXPECT_NEAR(vr(), 0.29, kTight);
}

// `and stop` from 0.5 m/s: the brake uses the acceleration in force when it starts, and the
// condition model locates it with the same one. After the ramp (SSO 0.25 at 1 s) acceleration
// 0.25: braking takes 0.5^2 / (2 0.25) = 0.5 m, so it starts at SSO 0.5, t = 1.5 s, and ends at
// rest at 3.5 s on SSO = 1 (with 0.5 m/s^2 it would start at 2.0 and end at 3.0).
TEST_F(ReconfigureTest, AndStopBrakesAtTheNewAcceleration) {
  exec("gostraight in 0.5 until SSO = 1 and stop");
  tickTo(1.2);
  LegParameters next = params_;
  next.acceleration = 0.25;
  ASSERT_TRUE(engine_->reconfigure(next).success);
  tickTo(2.0);
  EXPECT_NEAR(vr(), 0.5 - 0.25 * 0.5, kEvent);
  tickTo(3.2);
  EXPECT_NEAR(vr(), 0.5 - 0.25 * 1.7, kEvent);
  tickTo(3.6);
  const std::vector<Reply> terminated = all(Kind::kTerminated);
  ASSERT_EQ(terminated.size(), 1u);
  EXPECT_NEAR(terminated[0].time, 3.5, kEvent);
  EXPECT_NEAR(terminated[0].status.sso, 1.0, 1e-6);
}

// cmd_vel_timeout 2 s from the next tick: a Twist at 0.01 s is not timed out at 0.5 s + 0.01.
TEST_F(ReconfigureTest, TimeoutsApplyAtOnce) {
  tickTo(0.0);
  LegParameters next = params_;
  next.cmd_vel_timeout = 2.0;
  ASSERT_TRUE(engine_->reconfigure(next).success);
  tickTo(0.01);
  Twist twist;
  twist.linear[0] = 0.2;
  ASSERT_EQ(engine_->velocity(twist, 0.01).outcome, TwistResult::Outcome::kApplied);
  tickTo(1.5);
  EXPECT_NEAR(vr(), 0.2, kTight) << "no cmd_vel timeout at 0.51 s";
  EXPECT_TRUE(engine_->takeNotices().empty());
  tickTo(2.5);  // deadline 2.01 s: decelerating at 0.5 m/s^2, at rest at 2.41 s
  EXPECT_NEAR(vr(), 0.0, kTight);
  EXPECT_EQ(engine_->takeNotices().size(), 1u);
}

// Refused: nothing changes, neither at once nor at the next tick.
TEST_F(ReconfigureTest, AnInvalidValueIsRefusedAndNothingChanges) {
  LegParameters next = params_;
  next.acceleration = -1.0;
  ExecuteResult r = engine_->reconfigure(next);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.message, "acceleration must be > 0, got -1");
  next = params_;
  next.tread = 0.5;
  r = engine_->reconfigure(next);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.message, "tread cannot change at run time");
  next = params_;
  next.control_rate = 50.0;
  EXPECT_EQ(engine_->reconfigure(next).message, "control_rate cannot change at run time");
  next = params_;
  next.fifo_capacity = 3;
  EXPECT_EQ(engine_->reconfigure(next).message, "fifo_capacity cannot change at run time");
  next = params_;
  next.wheel_radius = 0.1;
  EXPECT_EQ(engine_->reconfigure(next).message, "wheel_radius cannot change at run time");
  exec("gostraight in 0.5 until SSO = 1");
  tickTo(0.4);
  EXPECT_NEAR(vr(), 0.2, kTight);  // 0.5 m/s^2
  EXPECT_DOUBLE_EQ(engine_->parameters().acceleration, 0.5);
  EXPECT_DOUBLE_EQ(engine_->parameters().tread, 0.36);
}

// Two calls before a tick: the second is what applies.
TEST_F(ReconfigureTest, TheLastCallBeforeATickApplies) {
  tickTo(0.0);
  LegParameters next = params_;
  next.acceleration = 0.25;
  ASSERT_TRUE(engine_->reconfigure(next).success);
  next.acceleration = 0.1;
  ASSERT_TRUE(engine_->reconfigure(next).success);
  EXPECT_DOUBLE_EQ(engine_->parameters().acceleration, 0.5) << "staged until the next tick";
  tickTo(0.01);
  EXPECT_DOUBLE_EQ(engine_->parameters().acceleration, 0.1);
  exec("gostraight in 0.5 until SSO = 1");
  tickTo(1.01);  // started at the tick at 0.02: v = 0.1 (1.01 - 0.02)
  EXPECT_NEAR(vr(), 0.1 * 0.99, kTight);
}

}  // namespace
}  // namespace core
}  // namespace yamabico_leg
