// Unit tests of the interval signals (paper 2.2.2 (3)): thresholds at reference +- interval on SS
// (SSI) or DD (DDI), the next interval counted from the exact threshold, the tick rollback and
// the coordinate shift of `update`. Expected instants by hand on constant-speed pieces.
#include "yamabico_leg/core/engine/interval_signals.h"

#include <gtest/gtest.h>

namespace yamabico_leg {
namespace core {
namespace engine {
namespace {

WheelSpeedPiece constant(double vr, double vl) {
  WheelSpeedPiece p;
  p.right.c0 = vr;
  p.left.c0 = vl;
  return p;
}

TEST(IntervalSignalsTest, InactiveUntilSet) {
  IntervalSignals signals;
  const ConditionModel m(constant(0.5, 0.5), PathState{}, true, LegParameters{}, CoordinateBase{});
  EXPECT_FALSE(signals[Interval::kSSI].active);
  EXPECT_FALSE(signals.locate(Interval::kSSI, m, 100.0));
}

TEST(IntervalSignalsTest, SSIEveryIntervalFromTheSet) {
  IntervalSignals signals;
  signals.set(Interval::kSSI, 0.1, PathState{0, 0, 0, 2.0});
  EXPECT_TRUE(signals[Interval::kSSI].active);
  EXPECT_EQ(signals[Interval::kSSI].reference, 2.0);
  // SS = 2 + 0.5 t reaches 2.1 at t = 0.2.
  const ConditionModel m(constant(0.5, 0.5), PathState{0, 0, 0, 2.0}, true, LegParameters{},
                         CoordinateBase{});
  const std::optional<IntervalSignals::Crossing> c = signals.locate(Interval::kSSI, m, 1.0);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->time, 0.2, 1e-12);
  EXPECT_NEAR(c->threshold, 2.1, 1e-15);
  EXPECT_FALSE(signals.locate(Interval::kSSI, m, 0.1));
  signals.passed(Interval::kSSI, *c);
  EXPECT_EQ(signals[Interval::kSSI].reference, c->threshold);
  // DDI is independent and still off.
  EXPECT_FALSE(signals.locate(Interval::kDDI, m, 1.0));
}

TEST(IntervalSignalsTest, DDIBackwardsCrossesTheLowerThreshold) {
  IntervalSignals signals;
  signals.set(Interval::kDDI, 0.5, PathState{0, 0, 1.0, 0});
  // Spin right: DD = 1 + (-0.18 - 0.18) / 0.36 t = 1 - t reaches 0.5 at t = 0.5.
  const ConditionModel m(constant(-0.18, 0.18), PathState{0, 0, 1.0, 0}, true, LegParameters{},
                         CoordinateBase{});
  const std::optional<IntervalSignals::Crossing> c = signals.locate(Interval::kDDI, m, 2.0);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->time, 0.5, 1e-12);
  EXPECT_NEAR(c->threshold, 0.5, 1e-15);
}

TEST(IntervalSignalsTest, ResetStopsTheSignals) {
  IntervalSignals signals;
  signals.set(Interval::kSSI, 0.1, PathState{});
  signals.reset(Interval::kSSI);
  const ConditionModel m(constant(0.5, 0.5), PathState{}, true, LegParameters{}, CoordinateBase{});
  EXPECT_FALSE(signals.locate(Interval::kSSI, m, 10.0));
}

TEST(IntervalSignalsTest, RollbackReturnsToTheTickReferenceAndShiftMovesBoth) {
  IntervalSignals signals;
  signals.set(Interval::kSSI, 0.1, PathState{0, 0, 0, 1.0});
  signals.markTick();
  signals.passed(Interval::kSSI, IntervalSignals::Crossing{0.2, 1.1});
  signals.shift(Interval::kSSI, 3.0);  // update (SS, SS + 3)
  EXPECT_DOUBLE_EQ(signals[Interval::kSSI].reference, 4.1);
  signals.rollback();
  EXPECT_DOUBLE_EQ(signals[Interval::kSSI].reference, 4.0);
  EXPECT_TRUE(signals[Interval::kSSI].active);
}

TEST(IntervalSignalsTest, SignalledValue) {
  const PathState pose{1, 2, 3, 4};
  EXPECT_EQ(signalledValue(Interval::kSSI, pose), 4.0);
  EXPECT_EQ(signalledValue(Interval::kDDI, pose), 3.0);
}

}  // namespace
}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
