// Unit tests of the transient profiler (paper 2.2.1 (4), doc/contract.md 4.3): durations,
// accelerations in both modes, breakpoints, and snapping to the targets. Expected values by hand: a
// wheel changing by dV at acceleration a takes |dV| / a; synchronized, the larger change sets the
// duration T and each wheel accelerates at dV / T.
#include "yamabico_leg/core/transient_profiler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace yamabico_leg {
namespace core {
namespace {

constexpr double kTight = 1e-12;
constexpr double kInf = std::numeric_limits<double>::infinity();

class TransientProfilerTest : public ::testing::Test {
 protected:
  TransientProfiler synchronized_{0.5, TransientMode::kSynchronized};
  TransientProfiler independent_{0.5, TransientMode::kIndependent};
};

TEST_F(TransientProfilerTest, StartsAtRestAndConstant) {
  synchronized_.reset(0.0, 0.0);
  EXPECT_EQ(synchronized_.right(), 0.0);
  EXPECT_EQ(synchronized_.left(), 0.0);
  EXPECT_TRUE(synchronized_.constantSpeed());
  EXPECT_EQ(synchronized_.timeToBreakpoint(), kInf);
  EXPECT_EQ(synchronized_.acceleration(), 0.5);
  EXPECT_EQ(synchronized_.mode(), TransientMode::kSynchronized);
}

TEST_F(TransientProfilerTest, SynchronizedLargerChangeSetsDurationAndOtherIsScaled) {
  // turn with 0.5 in 0.3 from rest: targets 0.408 / 0.192. T = 0.408 / 0.5 = 0.816 s; right
  // accelerates at 0.5, left at 0.192 / 0.816.
  synchronized_.reset(0.0, 0.0);
  synchronized_.setTargets(0.408, 0.192);
  EXPECT_FALSE(synchronized_.constantSpeed());
  EXPECT_NEAR(synchronized_.timeToBreakpoint(), 0.816, kTight);
  EXPECT_NEAR(synchronized_.rightAcceleration(), 0.5, kTight);
  EXPECT_NEAR(synchronized_.leftAcceleration(), 0.192 / 0.816, kTight);
  EXPECT_EQ(synchronized_.rightTarget(), 0.408);
  EXPECT_EQ(synchronized_.leftTarget(), 0.192);
  const WheelSpeedPiece p = synchronized_.piece();
  EXPECT_EQ(p.right.c0, 0.0);
  EXPECT_NEAR(p.right.c1, 0.5, kTight);
  EXPECT_EQ(p.right.c2, 0.0);
  EXPECT_NEAR(p.left.c1, 0.192 / 0.816, kTight);
  // Halfway both are at half their change; the breakpoint is the remaining half.
  synchronized_.advance(0.408);
  EXPECT_NEAR(synchronized_.right(), 0.204, kTight);
  EXPECT_NEAR(synchronized_.left(), 0.096, kTight);
  EXPECT_NEAR(synchronized_.timeToBreakpoint(), 0.408, kTight);
  // Both arrive at the same instant: exactly on their targets.
  synchronized_.advance(synchronized_.timeToBreakpoint());
  EXPECT_EQ(synchronized_.right(), 0.408);
  EXPECT_EQ(synchronized_.left(), 0.192);
  EXPECT_TRUE(synchronized_.constantSpeed());
  EXPECT_EQ(synchronized_.timeToBreakpoint(), kInf);
  EXPECT_EQ(synchronized_.rightAcceleration(), 0.0);
  EXPECT_EQ(synchronized_.leftAcceleration(), 0.0);
}

TEST_F(TransientProfilerTest, SynchronizedDecelerationsHaveTheirSigns) {
  // gostraight 0.3 -> spin in 0.18: changes -0.12 and -0.48: T = 0.96 s, right -0.125 m/s^2,
  // left -0.5 m/s^2.
  synchronized_.reset(0.3, 0.3);
  synchronized_.setTargets(0.18, -0.18);
  EXPECT_NEAR(synchronized_.timeToBreakpoint(), 0.96, kTight);
  EXPECT_NEAR(synchronized_.rightAcceleration(), -0.125, kTight);
  EXPECT_NEAR(synchronized_.leftAcceleration(), -0.5, kTight);
}

TEST_F(TransientProfilerTest, SynchronizedUnchangedWheelStaysConstant) {
  // Only the left wheel changes (0.3 -> 0.5): T = 0.4 s, right acceleration 0.
  synchronized_.reset(0.3, 0.3);
  synchronized_.setTargets(0.3, 0.5);
  EXPECT_NEAR(synchronized_.timeToBreakpoint(), 0.4, kTight);
  EXPECT_EQ(synchronized_.rightAcceleration(), 0.0);
  EXPECT_NEAR(synchronized_.leftAcceleration(), 0.5, kTight);
  synchronized_.advance(0.4);
  EXPECT_EQ(synchronized_.right(), 0.3);
  EXPECT_EQ(synchronized_.left(), 0.5);
  EXPECT_TRUE(synchronized_.constantSpeed());
}

TEST_F(TransientProfilerTest, IndependentEachWheelUsesAccelerationAndArrivesApart) {
  // Targets 0.408 / 0.192 at 0.5 m/s^2 each: left arrives at 0.384 s, right at 0.816 s.
  independent_.reset(0.0, 0.0);
  independent_.setTargets(0.408, 0.192);
  EXPECT_NEAR(independent_.rightAcceleration(), 0.5, kTight);
  EXPECT_NEAR(independent_.leftAcceleration(), 0.5, kTight);
  EXPECT_NEAR(independent_.timeToBreakpoint(), 0.384, kTight);
  independent_.advance(independent_.timeToBreakpoint());
  EXPECT_EQ(independent_.left(), 0.192);  // snapped
  EXPECT_NEAR(independent_.right(), 0.192, kTight);
  EXPECT_EQ(independent_.leftAcceleration(), 0.0);
  EXPECT_NEAR(independent_.rightAcceleration(), 0.5, kTight);
  EXPECT_FALSE(independent_.constantSpeed());
  EXPECT_NEAR(independent_.timeToBreakpoint(), 0.816 - 0.384, kTight);
  independent_.advance(independent_.timeToBreakpoint());
  EXPECT_EQ(independent_.right(), 0.408);
  EXPECT_TRUE(independent_.constantSpeed());
  EXPECT_EQ(independent_.timeToBreakpoint(), kInf);
}

TEST_F(TransientProfilerTest, IndependentDecelerationsHaveTheirSigns) {
  // 0.3 / 0.3 -> 0.18 / -0.18: right -0.5 for 0.24 s, left -0.5 for 0.96 s.
  independent_.reset(0.3, 0.3);
  independent_.setTargets(0.18, -0.18);
  EXPECT_NEAR(independent_.rightAcceleration(), -0.5, kTight);
  EXPECT_NEAR(independent_.leftAcceleration(), -0.5, kTight);
  EXPECT_NEAR(independent_.timeToBreakpoint(), 0.24, kTight);
  independent_.advance(0.24);
  EXPECT_EQ(independent_.right(), 0.18);
  EXPECT_NEAR(independent_.left(), 0.3 - 0.5 * 0.24, kTight);
  EXPECT_NEAR(independent_.timeToBreakpoint(), 0.72, kTight);
}

TEST_F(TransientProfilerTest, ExplicitAccelerationOverridesOwn) {
  // Braking 0.5 -> 0 at 1.25 m/s^2 (an `and stop` inside the braking distance): 0.4 s.
  synchronized_.reset(0.5, 0.5);
  synchronized_.setTargets(0.0, 0.0, 1.25);
  EXPECT_NEAR(synchronized_.timeToBreakpoint(), 0.4, kTight);
  EXPECT_NEAR(synchronized_.rightAcceleration(), -1.25, kTight);
  EXPECT_NEAR(synchronized_.leftAcceleration(), -1.25, kTight);
  // <= 0 means the profiler's own acceleration.
  synchronized_.reset(0.5, 0.5);
  synchronized_.setTargets(0.0, 0.0, 0.0);
  EXPECT_NEAR(synchronized_.timeToBreakpoint(), 1.0, kTight);
}

TEST_F(TransientProfilerTest, SameTargetsMeanNoTransient) {
  synchronized_.reset(0.3, 0.3);
  synchronized_.setTargets(0.3, 0.3);
  EXPECT_TRUE(synchronized_.constantSpeed());
  EXPECT_EQ(synchronized_.timeToBreakpoint(), kInf);
  EXPECT_EQ(synchronized_.rightAcceleration(), 0.0);
  independent_.reset(-0.2, 0.2);
  independent_.setTargets(-0.2, 0.2);
  EXPECT_TRUE(independent_.constantSpeed());
}

TEST_F(TransientProfilerTest, SteppingByControlPeriodsSnapsExactlyOnTarget) {
  // 0.816 s in 10 ms steps (the last one cut at the breakpoint) accumulates rounding; the arrival
  // must still be exactly the target, so that CNS, STR and `speed =` hold exactly.
  synchronized_.reset(0.0, 0.0);
  synchronized_.setTargets(0.408, 0.192);
  int steps = 0;
  while (!synchronized_.constantSpeed() && steps < 1000) {
    synchronized_.advance(std::min(0.01, synchronized_.timeToBreakpoint()));
    ++steps;
  }
  EXPECT_EQ(steps, 82);  // 81 full periods and the last 6 ms
  EXPECT_EQ(synchronized_.right(), 0.408);
  EXPECT_EQ(synchronized_.left(), 0.192);
}

TEST_F(TransientProfilerTest, RetargetingMidTransientStartsFromPresentSpeeds) {
  // 0 -> 0.4 (both), advanced 0.4 s to 0.2; then target 0: from 0.2 the change is 0.2: 0.4 s.
  synchronized_.reset(0.0, 0.0);
  synchronized_.setTargets(0.4, 0.4);
  synchronized_.advance(0.4);
  EXPECT_NEAR(synchronized_.right(), 0.2, kTight);
  synchronized_.setTargets(0.0, 0.0);
  EXPECT_NEAR(synchronized_.timeToBreakpoint(), 0.4, kTight);
  EXPECT_NEAR(synchronized_.rightAcceleration(), -0.5, kTight);
}

TEST_F(TransientProfilerTest, ResetJumpsWithoutTransient) {
  synchronized_.reset(0.0, 0.0);
  synchronized_.setTargets(0.408, 0.192);
  synchronized_.advance(0.1);
  synchronized_.reset(0.0, 0.0);  // emergency stop
  EXPECT_EQ(synchronized_.right(), 0.0);
  EXPECT_EQ(synchronized_.left(), 0.0);
  EXPECT_EQ(synchronized_.rightTarget(), 0.0);
  EXPECT_TRUE(synchronized_.constantSpeed());
  EXPECT_EQ(synchronized_.timeToBreakpoint(), kInf);
}

}  // namespace
}  // namespace core
}  // namespace yamabico_leg
