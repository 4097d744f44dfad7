// The goal planner's model of the robot: the core itself. A command text runs through a fresh
// LegEngine on the ideal KinematicSimulator, from rest at the origin, until the leg is idle and at
// rest. ROS-free.
#pragma once

#include <string>
#include <vector>

#include "yamabico_leg/core/leg_parameters.h"
#include "yamabico_leg/core/leg_variables.h"
#include "yamabico_leg/planner/pose2.h"

namespace yamabico_leg {
namespace planner {

struct ModelRun {
  bool ok = false;    // the text was accepted, every command TERMINATED and the leg came to rest
  std::string error;  // why not
  Pose2 rest;         // the rest pose (leg status XX YY DD), start at (0, 0, 0)
  double duration = 0.0;                 // s, until rest
  std::vector<core::LegVariables> ends;  // the leg status at each command's TERMINATED instant
};

// `leg` with its control period replaced by `period` (events are located inside the period, so
// the path does not depend on it beyond rounding). Gives up after `time_limit` seconds of motion.
ModelRun runPlanModel(const std::string& text, const core::LegParameters& leg, double period,
                      double time_limit);

}  // namespace planner
}  // namespace yamabico_leg
