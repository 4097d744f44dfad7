// Unit tests of the condition model: the leg's quantities on one piece as polynomials in the
// piece's local time, and the instants at which they reach a target. Expected values by hand from
// SS(t) = s0 + (vr0 + vl0) / 2 t + (ar + al) / 4 t^2 and DD(t) = d0 + (vr0 - vl0) / tread t
// + (ar - al) / (2 tread) t^2.
#include "yamabico_leg/core/engine/condition_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace yamabico_leg {
namespace core {
namespace engine {
namespace {

constexpr double kTight = 1e-12;

WheelSpeedPiece piece(double vr0, double ar, double vl0, double al) {
  WheelSpeedPiece p;
  p.right.c0 = vr0;
  p.right.c1 = ar;
  p.left.c0 = vl0;
  p.left.c1 = al;
  return p;
}

TerminatingCondition variable(Variable v, double k) {
  TerminatingCondition c;
  c.kind = TerminatingCondition::Kind::kVariable;
  c.variable = v;
  c.value = k;
  return c;
}

ArmedCondition armed(TerminatingCondition c, int side) { return ArmedCondition{c, side}; }

class ConditionModelTest : public ::testing::Test {
 protected:
  LegParameters params_;  // tread 0.36, acceleration 0.5, synchronized
  PathState start_{1.0, 2.0, 0.3, 0.5};
};

TEST_F(ConditionModelTest, ArcLengthAndHeadingQuadratics) {
  // vr = 0.2 + 0.4 t, vl = 0.2 + 0.2 t: SS = 0.5 + 0.2 t + 0.15 t^2, DD = 0.3 + 0.1/0.36 t^2.
  const ConditionModel m(piece(0.2, 0.4, 0.2, 0.2), start_, false, params_, CoordinateBase{});
  const Quadratic ss = m.arcLength();
  EXPECT_NEAR(ss.a, 0.15, kTight);
  EXPECT_NEAR(ss.b, 0.2, kTight);
  EXPECT_NEAR(ss.c, 0.5, kTight);
  const Quadratic dd = m.heading();
  EXPECT_NEAR(dd.a, 0.1 / 0.36, kTight);
  EXPECT_NEAR(dd.b, 0.0, kTight);
  EXPECT_NEAR(dd.c, 0.3, kTight);
}

TEST_F(ConditionModelTest, OffsetsSubtractTheLatch) {
  const ConditionModel m(piece(0.2, 0.4, 0.2, 0.2), start_, false, params_, CoordinateBase{});
  const Latch latch{0.25, 0.5, 0.1, 0.2};
  const std::optional<Quadratic> sso = m.quadratic(variable(Variable::kSSO, 0), latch, false);
  ASSERT_TRUE(sso);
  EXPECT_NEAR(sso->c, 0.5 - 0.2, kTight);
  EXPECT_NEAR(sso->b, 0.2, kTight);
  EXPECT_NEAR(m.value(variable(Variable::kDDO, 0), latch, false), 0.3 - 0.1, kTight);
  EXPECT_NEAR(m.value(variable(Variable::kXXO, 0), latch, false), 1.0 - 0.25, kTight);
  EXPECT_NEAR(m.value(variable(Variable::kYYO, 0), latch, false), 2.0 - 0.5, kTight);
  EXPECT_NEAR(m.value(variable(Variable::kXX, 0), latch, false), 1.0, kTight);
  // XX YY are integrals of cos/sin, not quadratics.
  EXPECT_FALSE(m.quadratic(variable(Variable::kXX, 0), latch, false));
  EXPECT_FALSE(m.quadratic(variable(Variable::kYYO, 0), latch, false));
}

TEST_F(ConditionModelTest, SpeedIsTheRightWheelsForSpin) {
  const ConditionModel m(piece(0.2, 0.4, 0.1, -0.2), start_, false, params_, CoordinateBase{});
  TerminatingCondition speed;
  speed.kind = TerminatingCondition::Kind::kSpeed;
  speed.value = 0.6;
  EXPECT_NEAR(m.value(speed, Latch{}, true), 0.2, kTight);
  EXPECT_NEAR(m.value(speed, Latch{}, false), 0.15, kTight);
  // Right wheel: 0.2 + 0.4 t = 0.6 at t = 1; centre: 0.15 + 0.1 t = 0.6 at t = 4.5.
  const std::optional<double> spin = m.locate(armed(speed, +1), Latch{}, true, 10.0);
  ASSERT_TRUE(spin);
  EXPECT_NEAR(*spin, 1.0, 1e-12);
  const std::optional<double> centre = m.locate(armed(speed, +1), Latch{}, false, 10.0);
  ASSERT_TRUE(centre);
  EXPECT_NEAR(*centre, 4.5, 1e-12);
  EXPECT_FALSE(m.locate(armed(speed, +1), Latch{}, false, 4.0));
}

TEST_F(ConditionModelTest, LocatesSSReachedFromBelow) {
  // 0.5 + 0.2 t + 0.15 t^2 = 1: t = (-0.2 + sqrt(0.04 + 0.3)) / 0.3.
  const ConditionModel m(piece(0.2, 0.4, 0.2, 0.2), start_, false, params_, CoordinateBase{});
  const std::optional<double> t = m.locate(armed(variable(Variable::kSS, 1.0), +1), {}, false, 2);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, (-0.2 + std::sqrt(0.34)) / 0.3, 1e-12);
  // Armed from above (<= 0.4) while SS rises from 0.5: never on this piece.
  EXPECT_FALSE(m.locate(armed(variable(Variable::kSS, 0.4), -1), {}, false, 2));
  // Armed from below with the target already passed: at once.
  const std::optional<double> past =
      m.locate(armed(variable(Variable::kSS, 0.4), +1), {}, false, 2);
  ASSERT_TRUE(past);
  EXPECT_EQ(*past, 0.0);
}

TEST_F(ConditionModelTest, LocatesXXOnAStraightPiece) {
  // Heading 0, both wheels at 0.5 m/s from x = 1: XX = 2 at t = 2.
  const PathState start{1.0, 0.0, 0.0, 0.0};
  const ConditionModel m(piece(0.5, 0.0, 0.5, 0.0), start, true, params_, CoordinateBase{});
  const std::optional<double> t = m.locate(armed(variable(Variable::kXX, 2.0), +1), {}, false, 3);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 2.0, 1e-9);
  EXPECT_FALSE(m.locate(armed(variable(Variable::kXX, 2.0), +1), {}, false, 1.5));
}

TEST_F(ConditionModelTest, StraightAndConstantSpeed) {
  TerminatingCondition str;
  str.kind = TerminatingCondition::Kind::kStraight;
  TerminatingCondition cns;
  cns.kind = TerminatingCondition::Kind::kConstantSpeed;
  // VR - VL = 0.2 - 0.2 t: straight at t = 1 (aimed half the 1e-9 band early).
  const ConditionModel converging(piece(0.3, -0.1, 0.1, 0.1), start_, false, params_,
                                  CoordinateBase{});
  const std::optional<double> t = converging.locate(armed(str, +1), {}, false, 2.0);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 1.0 - 0.5e-9 / 0.2, 1e-15);
  EXPECT_FALSE(converging.locate(armed(str, +1), {}, false, 0.5));
  EXPECT_FALSE(converging.locate(armed(cns, +1), {}, false, 2.0));  // in a transient
  const ConditionModel diverging(piece(0.3, 0.1, 0.1, 0.1), start_, true, params_,
                                 CoordinateBase{});
  EXPECT_FALSE(diverging.locate(armed(str, +1), {}, false, 100.0));
  EXPECT_EQ(diverging.locate(armed(cns, +1), {}, false, 2.0), 0.0);
}

TEST_F(ConditionModelTest, BrakingDisplacementBothModes) {
  // Synchronized from (0.4, 0.2) at 0.5: T = 0.8 s, right 0.16 m, left 0.08 m: SS 0.12, DD
  // 0.08 / 0.36. Independent: right 0.16, left 0.04: SS 0.10.
  const ConditionModel sync(piece(0, 0, 0, 0), start_, true, params_, CoordinateBase{});
  EXPECT_NEAR(sync.brakingDisplacement(0.4, 0.2, false), 0.12, kTight);
  EXPECT_NEAR(sync.brakingDisplacement(0.4, 0.2, true), 0.08 / 0.36, kTight);
  LegParameters independent = params_;
  independent.transient = TransientMode::kIndependent;
  const ConditionModel ind(piece(0, 0, 0, 0), start_, true, independent, CoordinateBase{});
  EXPECT_NEAR(ind.brakingDisplacement(0.4, 0.2, false), 0.10, kTight);
  EXPECT_NEAR(ind.brakingDisplacement(-0.4, -0.4, false), -0.16, kTight);
}

TEST_F(ConditionModelTest, BrakeInstantLeavesExactlyTheBrakingDistance) {
  // 0.4 m/s from SSO = 0 towards 1: braking takes 0.4^2 / (2 * 0.5) = 0.16 m, so the brake starts
  // when 1 - 0.4 t = 0.16, t = 2.1 s.
  const PathState start{0.0, 0.0, 0.0, 0.0};
  const ConditionModel m(piece(0.4, 0.0, 0.4, 0.0), start, true, params_, CoordinateBase{});
  const ArmedCondition stop = armed(variable(Variable::kSSO, 1.0), +1);
  const std::optional<double> t = m.locateBrake(stop, Latch{}, 5.0);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 2.1, 1e-9);
  EXPECT_FALSE(m.locateBrake(stop, Latch{}, 2.0));
}

}  // namespace
}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
