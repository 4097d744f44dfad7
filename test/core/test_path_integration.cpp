// Unit tests of advancePath: constant speeds against the closed forms of a straight line, a circle
// arc and a spin; polynomial speeds (trochoids) against a composite Simpson integration written
// here. Nothing is computed by the code under test to make an expectation.
#include "yamabico_leg/core/path_integration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace yamabico_leg {
namespace core {
namespace {

constexpr double kTread = 0.36;
constexpr double kTight = 1e-12;
constexpr double kSimpson = 1e-10;

WheelSpeedPiece constant(double right, double left) {
  WheelSpeedPiece p;
  p.right = SpeedPolynomial{right, 0.0, 0.0};
  p.left = SpeedPolynomial{left, 0.0, 0.0};
  return p;
}

PathState at(double x, double y, double theta, double s) {
  PathState p;
  p.x = x;
  p.y = y;
  p.theta = theta;
  p.s = s;
  return p;
}

// Reference by composite Simpson (n steps) for a piece whose wheel speeds are the polynomials
// vr(t) = r0 + r1 t + r2 t^2, vl(t) likewise, from `start`: theta and s in closed form.
PathState simpson(const PathState& start, double r0, double r1, double r2, double l0, double l1,
                  double l2, double tread, double duration, int n) {
  const auto v = [&](double t) { return 0.5 * ((r0 + l0) + (r1 + l1) * t + (r2 + l2) * t * t); };
  const auto theta = [&](double t) {
    return start.theta +
           ((r0 - l0) * t + (r1 - l1) * t * t / 2.0 + (r2 - l2) * t * t * t / 3.0) / tread;
  };
  const double h = duration / n;
  double sx = 0.0, sy = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = i * h;
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    sx += w * v(t) * std::cos(theta(t));
    sy += w * v(t) * std::sin(theta(t));
  }
  PathState end;
  end.x = start.x + sx * h / 3.0;
  end.y = start.y + sy * h / 3.0;
  end.theta = theta(duration);
  end.s = start.s + 0.5 * ((r0 + l0) * duration + (r1 + l1) * duration * duration / 2.0 +
                           (r2 + l2) * duration * duration * duration / 3.0);
  return end;
}

class PathIntegrationTest : public ::testing::Test {
 protected:
  static void expectState(const PathState& got, const PathState& want, double tolerance) {
    EXPECT_NEAR(got.x, want.x, tolerance);
    EXPECT_NEAR(got.y, want.y, tolerance);
    EXPECT_NEAR(got.theta, want.theta, tolerance);
    EXPECT_NEAR(got.s, want.s, tolerance);
  }
};

TEST_F(PathIntegrationTest, ConstantEqualSpeedsGiveStraightLine) {
  // v = 0.4 m/s for 2.5 s from (1, 2) heading 0.3: 1 m along the heading; s += 1.
  const PathState end = advancePath(at(1.0, 2.0, 0.3, 5.0), constant(0.4, 0.4), kTread, 2.5);
  expectState(end, at(1.0 + std::cos(0.3), 2.0 + std::sin(0.3), 0.3, 6.0), kTight);
}

TEST_F(PathIntegrationTest, BackwardStraightDecreasesS) {
  // v = -0.2 m/s for 3 s heading pi/2: y -= 0.6 and the signed arc length s -= 0.6 (doc/contract.md
  // 1).
  const double half_pi = 1.5707963267948966;
  const PathState end = advancePath(at(0.0, 0.0, half_pi, 1.0), constant(-0.2, -0.2), kTread, 3.0);
  expectState(end, at(0.0, -0.6, half_pi, 0.4), kTight);
}

TEST_F(PathIntegrationTest, ConstantUnequalSpeedsGiveCircleArc) {
  // VR 0.408, VL 0.192: v = 0.3, w = 0.216 / 0.36 = 0.6 rad/s, radius v / w = 0.5. 7 s turn by
  // 4.2 rad (more than half a revolution). From (1, -1) heading 0.7:
  // x = x0 + R (sin(th0 + w T) - sin th0), y = y0 - R (cos(th0 + w T) - cos th0).
  const double th0 = 0.7, th1 = 0.7 + 4.2;
  const PathState end = advancePath(at(1.0, -1.0, th0, 0.0), constant(0.408, 0.192), kTread, 7.0);
  expectState(end,
              at(1.0 + 0.5 * (std::sin(th1) - std::sin(th0)),
                 -1.0 - 0.5 * (std::cos(th1) - std::cos(th0)), th1, 2.1),
              kTight);
}

TEST_F(PathIntegrationTest, ClockwiseArcForFasterLeftWheel) {
  // VR 0.192, VL 0.408: w = -0.6, the centre of the circle on the right (y < 0) from the origin.
  const PathState end = advancePath(at(0.0, 0.0, 0.0, 0.0), constant(0.192, 0.408), kTread, 2.0);
  expectState(end, at(0.5 * std::sin(1.2), -0.5 * (1.0 - std::cos(1.2)), -1.2, 0.6), kTight);
}

TEST_F(PathIntegrationTest, SpinChangesOnlyHeading) {
  // VR = -VL = 0.2: v = 0, w = 0.4 / 0.36 rad/s; 20 s is more than three revolutions.
  const PathState end = advancePath(at(0.3, -0.4, 1.0, 2.0), constant(0.2, -0.2), kTread, 20.0);
  expectState(end, at(0.3, -0.4, 1.0 + 0.4 / kTread * 20.0, 2.0), kTight);
}

TEST_F(PathIntegrationTest, ZeroDurationIsIdentity) {
  WheelSpeedPiece p;
  p.right = SpeedPolynomial{0.3, 0.5, 0.1};
  p.left = SpeedPolynomial{0.1, -0.5, 0.0};
  const PathState start = at(1.0, 2.0, 3.0, 4.0);
  expectState(advancePath(start, p, kTread, 0.0), start, 0.0);
}

TEST_F(PathIntegrationTest, LinearSpeedsTrochoidEqualsSimpson) {
  // A transient: VR = 0.1 + 0.5 t, VL = 0.3 - 0.2 t for 3 s (yaw rate changes sign).
  WheelSpeedPiece p;
  p.right = SpeedPolynomial{0.1, 0.5, 0.0};
  p.left = SpeedPolynomial{0.3, -0.2, 0.0};
  const PathState start = at(0.5, 0.25, -0.4, 1.0);
  expectState(advancePath(start, p, kTread, 3.0),
              simpson(start, 0.1, 0.5, 0.0, 0.3, -0.2, 0.0, kTread, 3.0, 100000), kSimpson);
}

TEST_F(PathIntegrationTest, FastSpinningTrochoidEqualsSimpson) {
  // Opposite accelerations: the yaw rate grows to (1.5 + 1.5) / 0.36 = 8.3 rad/s over 3 s, about
  // two revolutions in all, while the centre creeps forward at 0.05 m/s.
  WheelSpeedPiece p;
  p.right = SpeedPolynomial{0.05, 0.5, 0.0};
  p.left = SpeedPolynomial{0.05, -0.5, 0.0};
  const PathState start = at(0.0, 0.0, 0.0, 0.0);
  expectState(advancePath(start, p, kTread, 3.0),
              simpson(start, 0.05, 0.5, 0.0, 0.05, -0.5, 0.0, kTread, 3.0, 100000), kSimpson);
}

TEST_F(PathIntegrationTest, QuadraticSpeedsEqualSimpson) {
  // Degree-2 wheel speeds (the odometry's corrected pieces).
  WheelSpeedPiece p;
  p.right = SpeedPolynomial{0.2, 0.1, -0.05};
  p.left = SpeedPolynomial{0.1, 0.3, 0.02};
  const PathState start = at(-1.0, 0.5, 2.0, -0.3);
  expectState(advancePath(start, p, kTread, 2.5),
              simpson(start, 0.2, 0.1, -0.05, 0.1, 0.3, 0.02, kTread, 2.5, 100000), kSimpson);
}

TEST_F(PathIntegrationTest, SplittingAPieceGivesTheSameEnd) {
  // VR = 0.1 + 0.5 t, VL = 0.3 - 0.2 t: over [0, 1] then, re-expressed at t = 1 (VR 0.6 + 0.5 u,
  // VL 0.1 - 0.2 u), over [1, 3]; equals the Simpson reference of the whole 3 s.
  WheelSpeedPiece first;
  first.right = SpeedPolynomial{0.1, 0.5, 0.0};
  first.left = SpeedPolynomial{0.3, -0.2, 0.0};
  WheelSpeedPiece second;
  second.right = SpeedPolynomial{0.6, 0.5, 0.0};
  second.left = SpeedPolynomial{0.1, -0.2, 0.0};
  const PathState start = at(0.0, 0.0, 0.0, 0.0);
  const PathState mid = advancePath(start, first, kTread, 1.0);
  const PathState end = advancePath(mid, second, kTread, 2.0);
  expectState(end, simpson(start, 0.1, 0.5, 0.0, 0.3, -0.2, 0.0, kTread, 3.0, 100000), kSimpson);
}

}  // namespace
}  // namespace core
}  // namespace yamabico_leg
