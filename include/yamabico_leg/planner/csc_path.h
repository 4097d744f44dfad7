// Ideal turn-straight-turn paths (Dubins' CSC words) of a robot that drives forward on circles of
// one radius: the geometry without the paper's transients (section 2.2.1 (4)), used as the goal
// planner's initial guess. ROS-free.
#pragma once

#include <optional>

#include "yamabico_leg/planner/pose2.h"

namespace yamabico_leg {
namespace planner {

struct CscPath {
  int first_turn = 1;  // +1 left (counter-clockwise), -1 right
  int second_turn = 1;
  double first_angle = 0.0;   // rad, signed like first_turn, |angle| in [0, 2 pi)
  double straight = 0.0;      // m, >= 0
  double second_angle = 0.0;  // rad, signed like second_turn, |angle| in [0, 2 pi)
  double radius = 0.0;        // m, > 0

  double length() const;  // centre path length
};

// The CSC path from `start` to `goal` (poses of the same frame) turning first to `first_turn`,
// then straight, then to `second_turn` (+1 left, -1 right), on circles of `radius` > 0. Empty
// when that word has no path (a left-right or right-left word whose circles overlap).
std::optional<CscPath> idealCscPath(const Pose2& start, const Pose2& goal, double radius,
                                    int first_turn, int second_turn);

}  // namespace planner
}  // namespace yamabico_leg
