// TimeOrigin: the ROS time of engine time 0 (README, "Time, threads and faults"). Fixed before
// the control and publish threads start, then never changed: every thread reads its own copy.
//
// Classes: TimeOrigin (an immutable value).
#pragma once

#include <ros/time.h>

namespace yamabico_leg {

class TimeOrigin {
 public:
  TimeOrigin() = default;
  explicit TimeOrigin(const ros::Time& ros_time) : ros_time_(ros_time) {}
  const ros::Time& rosTime() const { return ros_time_; }
  // The ROS time of an engine instant (seconds after the origin).
  ros::Time stamp(double engine_time) const { return ros_time_ + ros::Duration(engine_time); }

 private:
  ros::Time ros_time_;
};

}  // namespace yamabico_leg
