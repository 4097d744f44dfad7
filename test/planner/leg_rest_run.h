// Runs a command text on a fresh leg, the way the leg node would: a LegEngine at the leg's own
// control rate on a KinematicSimulator (ideal, or with the given options), the robot placed at a
// start pose (the simulator's true pose and the leg status through `update`), ticked until the leg
// is idle and at rest, then `settle` seconds more (a motor lag finishes). Independent of the
// planner's own model run (another period, another driver instance, a start away from the origin).
// Header-only; shared by test_goal_planner and bench/planner_accuracy.
#pragma once

#include <cmath>
#include <string>

#include "yamabico_leg/core/kinematic_simulator.h"
#include "yamabico_leg/core/leg_engine.h"
#include "yamabico_leg/core/leg_variables.h"
#include "yamabico_leg/planner/pose2.h"

namespace yamabico_leg {
namespace planner {
namespace testing {

struct LegRest {
  bool accepted = false;
  bool idle = false;  // came to rest with nothing left to do
  int finals = 0;     // TERMINATED replies
  int failures = 0;   // CANCELLED, ABORTED or ERROR replies
  Pose2 status;       // leg status XX YY DD at rest
  Pose2 truth;        // the simulator's true pose at rest
  double time = 0.0;  // s, the first tick at rest
};

inline LegRest runOnLeg(const std::string& text, const Pose2& start, const core::LegParameters& leg,
                        const core::SimulatorOptions& options = {}, double limit = 600.0,
                        double settle = 0.0) {
  LegRest rest;
  core::KinematicSimulator simulator(leg.tread, leg.wheel_radius, options);
  core::PathState pose;
  pose.x = start.x;
  pose.y = start.y;
  pose.theta = start.theta;
  simulator.setTruePose(pose);
  core::LegEngine engine(leg, &simulator);
  const double period = leg.controlPeriod();
  engine.tick(0.0);
  const std::string place = "update (XX, " + core::formatNumber(start.x) + "); update (YY, " +
                            core::formatNumber(start.y) + "); update (DD, " +
                            core::formatNumber(start.theta) + ")";
  if (!engine.execute(place).success) return rest;
  rest.accepted = engine.execute(text).success;
  if (!rest.accepted) return rest;
  long k = 1;
  for (; static_cast<double>(k) * period <= limit; ++k) {
    engine.tick(static_cast<double>(k) * period);
    if (!engine.busy() && engine.atRest()) {
      rest.idle = true;
      break;
    }
  }
  rest.time = static_cast<double>(k) * period;
  const long settle_ticks = static_cast<long>(std::ceil(settle / period));
  for (long j = 1; j <= settle_ticks; ++j) engine.tick(static_cast<double>(k + j) * period);
  for (const core::Reply& reply : engine.takeReplies()) {
    if (reply.kind == core::Reply::Kind::kTerminated) ++rest.finals;
    if (reply.kind == core::Reply::Kind::kCancelled || reply.kind == core::Reply::Kind::kAborted ||
        reply.kind == core::Reply::Kind::kError) {
      ++rest.failures;
    }
  }
  const core::LegVariables& status = engine.status();
  rest.status = Pose2{status.xx, status.yy, status.dd};
  rest.truth = Pose2{simulator.truePose().x, simulator.truePose().y, simulator.truePose().theta};
  return rest;
}

}  // namespace testing
}  // namespace planner
}  // namespace yamabico_leg
