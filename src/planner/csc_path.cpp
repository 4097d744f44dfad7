#include "yamabico_leg/planner/csc_path.h"

#include <cmath>

namespace yamabico_leg {
namespace planner {
namespace {

// The signed angle turned in direction `turn` (+1 counter-clockwise) from `from` to `to`:
// turn * [0, 2 pi). A full turn that is zero up to rounding is zero, not 2 pi.
double turnAngle(double from, double to, int turn) {
  const double two_pi = 2.0 * M_PI;
  double a = std::fmod(turn * (to - from), two_pi);
  if (a < 0.0) a += two_pi;
  if (a > two_pi - 1e-12) a = 0.0;
  return turn * a;
}

}  // namespace

double CscPath::length() const {
  return radius * (std::abs(first_angle) + std::abs(second_angle)) + straight;
}

std::optional<CscPath> idealCscPath(const Pose2& start, const Pose2& goal, double radius,
                                    int first_turn, int second_turn) {
  // Circle centres: to the left (turn +1) or right (-1) of each pose, `radius` away.
  const double c1x = start.x - first_turn * radius * std::sin(start.theta);
  const double c1y = start.y + first_turn * radius * std::cos(start.theta);
  const double c2x = goal.x - second_turn * radius * std::sin(goal.theta);
  const double c2y = goal.y + second_turn * radius * std::cos(goal.theta);
  const double dx = c2x - c1x, dy = c2y - c1y;
  const double d = std::hypot(dx, dy);
  // The tangent points are p_i = c_i + turn_i * radius * (sin psi, -cos psi) for the line's heading
  // psi, and p2 - p1 = l (cos psi, sin psi), so c2 - c1 = l u(psi) + (turn1 - turn2) radius
  // (sin psi, -cos psi): same turns, psi is the centres' bearing and l = d; opposite turns,
  // d^2 = l^2 + 4 radius^2 and the bearing is psi - atan2(2 turn1 radius, l).
  CscPath path;
  path.first_turn = first_turn;
  path.second_turn = second_turn;
  path.radius = radius;
  double psi;
  if (first_turn == second_turn) {
    path.straight = d;
    psi = d > 0.0 ? std::atan2(dy, dx) : start.theta;
  } else {
    if (d < 2.0 * radius) return std::nullopt;
    path.straight = std::sqrt(std::max(0.0, d * d - 4.0 * radius * radius));
    psi = std::atan2(dy, dx) + std::atan2(2.0 * first_turn * radius, path.straight);
  }
  path.first_angle = turnAngle(start.theta, psi, first_turn);
  path.second_angle = turnAngle(psi, goal.theta, second_turn);
  return path;
}

}  // namespace planner
}  // namespace yamabico_leg
