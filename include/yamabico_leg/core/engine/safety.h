// Velocity mode, stops, the emergency-stop lock and the brain watchdog (doc/contract.md 7.1, 7.2):
// their state and arithmetic. The period planner locates the two timeouts as events inside a
// control period; the facade (LegEngine) applies Twists and stops at the instant they are taken.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "yamabico_leg/core/leg_parameters.h"
#include "yamabico_leg/core/leg_variables.h"
#include "yamabico_leg/core/motion_command.h"
#include "yamabico_leg/core/transient_profiler.h"

namespace yamabico_leg {
namespace core {

// A velocity command as geometry_msgs/Twist carries it (m/s, rad/s). Only linear.x and angular.z
// are used (doc/contract.md 7.1).
struct Twist {
  std::array<double, 3> linear{};   // x y z
  std::array<double, 3> angular{};  // x y z
};

namespace engine {

// "linear.x" ... "angular.z": the field names of a Twist, in order linear x y z, angular x y z.
const char* twistFieldName(std::size_t i);
// The first field that is NaN or infinite ("angular.z"), or nothing.
std::optional<std::string> nonFiniteTwistField(const Twist& twist);
// The non-zero fields the leg ignores (all but linear.x and angular.z).
std::vector<std::string> ignoredTwistFields(const Twist& twist);
// rts = v + w * tread / 2, lts = v - w * tread / 2, scaled together to max_wheel_speed.
WheelTargets velocityTargets(double v, double omega, const LegParameters& parameters);

// True when the wheels move or are to move: a non-zero target or speed (the watchdog's rule).
bool moving(const TransientProfiler& profiler);

// The timeouts the period planner locates.
enum class Timeout { kCmdVel, kBrain };

class Safety {
 public:
  static constexpr double kNever = std::numeric_limits<double>::infinity();

  bool velocity() const { return velocity_; }
  bool locked() const { return locked_; }
  bool stopping() const { return stopping_; }
  double lastTwist() const { return last_twist_; }
  double lastActivity() const { return last_activity_; }

  // A Twist applied at `time`: velocity mode (again), its timeout from `time`.
  void twist(double time) {
    velocity_ = true;
    stopping_ = false;
    last_twist_ = time;
  }
  // Velocity mode ends (a motion command accepted, a stop, the cmd_vel timeout).
  void endVelocity() { velocity_ = false; }
  // A stop began: velocity mode ends, the wheels brake to rest.
  void beginStop() {
    velocity_ = false;
    stopping_ = true;
  }
  // A motion command started: the stop (if any) is over.
  void commandStarted() { stopping_ = false; }
  void setLocked(bool locked) { locked_ = locked; }
  // Anything from a client at `time` (doc/contract.md 7.2, brain watchdog).
  void activity(double time) {
    if (time > last_activity_) last_activity_ = time;
  }

  // The instant the cmd_vel timeout sets the targets to 0, kNever when off or not in velocity mode.
  double cmdVelDeadline(const LegParameters& p) const {
    return velocity_ && p.cmd_vel_timeout > 0.0 ? last_twist_ + p.cmd_vel_timeout : kNever;
  }
  // The instant from which the brain watchdog stops a moving leg, kNever when off; also never
  // while a stop already brakes or the leg is locked.
  double brainDeadline(const LegParameters& p) const {
    return p.brain_timeout > 0.0 && !stopping_ && !locked_ ? last_activity_ + p.brain_timeout
                                                           : kNever;
  }

  // The status's mode: `sequence` when a motion command executes or waits.
  LegMode mode(bool sequence, const TransientProfiler& profiler) const;

 private:
  bool velocity_ = false;
  bool locked_ = false;
  bool stopping_ = false;
  double last_twist_ = 0.0;
  double last_activity_ = 0.0;
};

}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
