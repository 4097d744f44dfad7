// The ideal turn-straight-turn geometry, against paths worked out by hand on the circles.
#include "yamabico_leg/planner/csc_path.h"

#include <gtest/gtest.h>

#include <cmath>

namespace yamabico_leg {
namespace planner {
namespace {

constexpr double kTight = 1e-12;

TEST(CscPath, StraightAheadHasNoTurns) {
  // Both left circles at y = 1, 5 apart: the line is the whole path; the turn angles are 0, not
  // a full turn (0 up to rounding).
  const auto path = idealCscPath({0, 0, 0}, {5, 0, 0}, 1.0, 1, 1);
  ASSERT_TRUE(path);
  EXPECT_NEAR(path->first_angle, 0.0, kTight);
  EXPECT_NEAR(path->straight, 5.0, kTight);
  EXPECT_NEAR(path->second_angle, 0.0, kTight);
  EXPECT_NEAR(path->length(), 5.0, kTight);
}

TEST(CscPath, StraightAheadAtAnAngleAwayFromTheOrigin) {
  // 3 m along heading 0.3 from (2, -1): the rounding of cos / sin must not turn into 2 pi.
  const Pose2 start{2.0, -1.0, 0.3};
  const Pose2 goal{2.0 + 3.0 * std::cos(0.3), -1.0 + 3.0 * std::sin(0.3), 0.3};
  for (int turn : {1, -1}) {
    const auto path = idealCscPath(start, goal, 0.5, turn, turn);
    ASSERT_TRUE(path);
    EXPECT_NEAR(path->first_angle, 0.0, 1e-9);
    EXPECT_NEAR(path->straight, 3.0, 1e-12);
    EXPECT_NEAR(path->second_angle, 0.0, 1e-9);
  }
}

TEST(CscPath, UTurnOnOneCircle) {
  // Goal (0, 2) heading pi: its left circle is the start's, centre (0, 1): a half turn, no line.
  const auto path = idealCscPath({0, 0, 0}, {0, 2, M_PI}, 1.0, 1, 1);
  ASSERT_TRUE(path);
  EXPECT_NEAR(path->straight, 0.0, kTight);
  EXPECT_NEAR(std::abs(path->first_angle) + std::abs(path->second_angle), M_PI, kTight);
  EXPECT_NEAR(path->length(), M_PI, kTight);
}

TEST(CscPath, LaneChangeLeftRight) {
  // Goal (4, 2, 0), R = 1: centres (0, 1) (left of the start) and (4, 1) (right of the goal),
  // d = 4, the inner tangent has l = sqrt(d^2 - 4 R^2) = sqrt(12) and heading
  // atan(2 R / l) = 30 degrees: turn left pi / 6, go sqrt(12), turn right pi / 6. Check: the
  // tangent point c1 + R (sin psi, -cos psi) = (0.5, 1 - cos 30deg) is where a left arc of 30
  // degrees from the origin ends, (sin 30deg, 1 - cos 30deg).
  const auto path = idealCscPath({0, 0, 0}, {4, 2, 0}, 1.0, 1, -1);
  ASSERT_TRUE(path);
  EXPECT_NEAR(path->first_angle, M_PI / 6.0, kTight);
  EXPECT_NEAR(path->straight, std::sqrt(12.0), kTight);
  EXPECT_NEAR(path->second_angle, -M_PI / 6.0, kTight);
  EXPECT_NEAR(path->length(), M_PI / 3.0 + std::sqrt(12.0), kTight);
}

TEST(CscPath, RightRightAroundToAGoalBehind) {
  // Goal (0, -2, pi), R = 1, RSR: both right circles have centre (0, -1): a half turn right.
  const auto path = idealCscPath({0, 0, 0}, {0, -2, M_PI}, 1.0, -1, -1);
  ASSERT_TRUE(path);
  EXPECT_NEAR(path->straight, 0.0, kTight);
  EXPECT_NEAR(path->first_angle + path->second_angle, -M_PI, kTight);
  EXPECT_LE(path->first_angle, 0.0);
  EXPECT_LE(path->second_angle, 0.0);
}

TEST(CscPath, OverlappingCirclesHaveNoInnerTangent) {
  // Goal at the start heading pi: the start's left circle (0, 1) is the goal's right circle, so
  // left-right has no tangent (d = 0 < 2 R); right-left likewise ((0, -1) both).
  EXPECT_FALSE(idealCscPath({0, 0, 0}, {0, 0, M_PI}, 1.0, 1, -1));
  EXPECT_FALSE(idealCscPath({0, 0, 0}, {0, 0, M_PI}, 1.0, -1, 1));
  // Same-direction words always exist.
  EXPECT_TRUE(idealCscPath({0, 0, 0}, {0, 0, M_PI}, 1.0, 1, 1));
  EXPECT_TRUE(idealCscPath({0, 0, 0}, {0, 0, M_PI}, 1.0, -1, -1));
}

}  // namespace
}  // namespace planner
}  // namespace yamabico_leg
