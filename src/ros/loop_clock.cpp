#include "loop_clock.h"

#include <cmath>

#include <ros/console.h>
#include <rosgraph_msgs/Clock.h>

namespace yamabico_leg {

ClockMode clockModeFor(bool use_sim_time, bool drive_clock) {
  if (!use_sim_time) return ClockMode::kWall;
  return drive_clock ? ClockMode::kDriven : ClockMode::kSimulated;
}

ClockRule clockRule(ClockMode mode, double realtime_factor) {
  ClockRule rule;
  rule.mode = mode;
  switch (mode) {
    case ClockMode::kWall:
      rule.description = "wall (steady) clock";
      break;
    case ClockMode::kSimulated:
      rule.follows_ros_time = true;
      rule.description = "simulated time (/clock)";
      break;
    case ClockMode::kDriven:
      rule.engine_per_wall = realtime_factor;
      rule.drives_clock = true;
      rule.description = "simulated time, /clock driven by this node";
      break;
  }
  return rule;
}

// ---------------------------------------------------------------------------------------------
// TickSchedule

TickSchedule::TickSchedule(const ClockRule& rule, double period, double max_control_gap)
    : rule_(rule),
      period_(period),
      batches_ticks_(rule.drives_clock && period / rule.engine_per_wall < 0.1 * kBatchSlack),
      max_control_gap_(max_control_gap) {}

double TickSchedule::wallSecondsToWait(double late) const {
  if (late >= 0.0) return 0.0;
  if (rule_.follows_ros_time) return 0.001;  // poll: /clock may jump at any moment
  return -late / rule_.engine_per_wall;
}

bool TickSchedule::isDue(double late) const {
  const double remaining = wallSecondsToWait(late);
  return remaining <= 0.0 || (batches_ticks_ && remaining < kBatchSlack);
}

TickSchedule::LateTick TickSchedule::onLate(uint64_t k, double late) const {
  LateTick action;
  action.skip_to = k;
  if (k == 0 || !(late > kLatePeriods * period_)) return action;
  if (rule_.drives_clock) {
    // Our own clock: slow down instead of racing to catch up.
    action.wall_origin_shift = late / rule_.engine_per_wall;
  } else {
    const double t = static_cast<double>(k) * period_;
    action.skip_to = static_cast<uint64_t>(std::floor((t + late) / period_));
  }
  return action;
}

// ---------------------------------------------------------------------------------------------
// LoopClock

LoopClock::LoopClock(ros::NodeHandle& nh, ClockMode mode, double realtime_factor, double period,
                     double max_control_gap)
    : rule_(clockRule(mode, realtime_factor)), schedule_(rule_, period, max_control_gap) {
  if (rule_.drives_clock) {
    const ros::WallTime now = ros::WallTime::now();
    origin_ = TimeOrigin(ros::Time(now.sec, now.nsec));
    clock_publisher_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    publish(0.0);
  } else {
    while (rule_.follows_ros_time && ros::ok() && !ros::Time::isValid()) {
      ROS_INFO_ONCE("use_sim_time is set: waiting for /clock (or set ~drive_clock true)");
      ros::WallDuration(0.01).sleep();
    }
    origin_ = TimeOrigin(ros::Time::now());
  }
  jumps_.reset(origin_.rosTime());
  wall_origin_ = std::chrono::steady_clock::now();
}

void LoopClock::publish(double engine_time) {
  rosgraph_msgs::Clock clock;
  clock.clock = origin_.stamp(engine_time);
  clock_publisher_.publish(clock);
}

void LoopClock::restart() {
  if (!rule_.drives_clock) {
    origin_ = TimeOrigin(ros::Time::now());
    jumps_.reset(origin_.rosTime());
  }
  wall_origin_ = std::chrono::steady_clock::now();
}

double LoopClock::takeJumpBack() {
  if (!rule_.follows_ros_time) return 0.0;
  return jumps_.observe(ros::Time::now());
}

TimeOrigin LoopClock::rebase(double engine_time) {
  const ros::Time now = ros::Time::now();
  jumps_.reset(now);
  origin_ = TimeOrigin::at(now, engine_time);
  return origin_;
}

double LoopClock::lateness(double t) const {
  // Simulated time is compared as ROS time (nanoseconds), as /clock gives it.
  if (rule_.follows_ros_time) return (ros::Time::now() - origin_.stamp(t)).toSec();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_origin_).count();
  return wall * rule_.engine_per_wall - t;
}

void LoopClock::shiftWallOrigin(double wall_seconds) {
  wall_origin_ += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(wall_seconds));
}

}  // namespace yamabico_leg
