#include "leg_publishers.h"

#include <utility>

#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>

#include "message_conversions.h"
#include "yamabico_leg/LegStatus.h"
#include "yamabico_leg/Reply.h"

namespace yamabico_leg {

LegPublishers::LegPublishers(ros::NodeHandle& nh, const ros::NodeHandle& private_nh,
                             const NodeOptions& options, bool publish_joint_states,
                             const ros::Publisher& clock_publisher)
    : options_(options),
      publish_tf_(options.publish_tf),
      clock_publisher_(clock_publisher),
      // Replies must never be dropped: a deep publisher queue (roscpp drops the oldest message
      // of a subscriber link beyond it) and, for the subscriber, a deep queue too (README, "A
      // brain of your own").
      reply_publisher_(nh.advertise<Reply>("leg/reply", 100000)),
      status_publisher_(nh.advertise<LegStatus>("leg/status", 10)),
      odom_publisher_(nh.advertise<nav_msgs::Odometry>("odom", 50)),
      reply_history_(static_cast<std::size_t>(options.reply_history)),
      path_visualizer_(nh, options.odom_frame, options.path_max_poses),
      diagnostics_(nh, private_nh, options.driver) {
  if (publish_joint_states) {
    joint_state_publisher_ = nh.advertise<sensor_msgs::JointState>("joint_states", 50);
  }
  if (options.publish_tf) tf_broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();
}

void LegPublishers::setPublishTf(bool enabled) { publish_tf_ = enabled; }

void LegPublishers::setTimeOrigin(const TimeOrigin& origin) {
  origin_ = origin;
  path_visualizer_.setTimeOrigin(origin);
}

void LegPublishers::publish(TickOutput& output) {
  const std::string& frame = options_.odom_frame;
  if (output.origin) setTimeOrigin(*output.origin);
  if (output.clock) {
    rosgraph_msgs::Clock clock;
    clock.clock = origin_.stamp(*output.clock);
    clock_publisher_.publish(clock);
  }
  for (const core::Reply& reply : output.replies) {
    // seq in publish order, 1, 2, ... (doc/contract.md 7.7): kept before it is published, so that
    // a client that sees it on leg/reply finds every earlier one in leg/replies.
    const Reply msg = toRos(reply, origin_.stamp(reply.time), frame, ++reply_seq_);
    reply_history_.add(msg);
    reply_publisher_.publish(msg);
    if (reply_listener_) reply_listener_(msg);
  }
  if (output.status) {
    status_publisher_.publish(
        toRos(output.status->status, origin_.stamp(output.status->time), frame));
  }
  if (!output.travelled.empty()) path_visualizer_.addTravelled(output.travelled);
  if (output.odometry) {
    const core::LegVariables& status = output.odometry->status;
    const ros::Time stamp = origin_.stamp(output.odometry->time);
    odom_publisher_.publish(toOdometry(status, options_.leg.tread, stamp, frame,
                                       options_.base_frame, options_.pose_covariance,
                                       options_.twist_covariance));
    if (publish_tf_) {
      // Advertised on the first transform when ~publish_tf was false at start.
      if (!tf_broadcaster_) tf_broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();
      tf_broadcaster_->sendTransform(toTransform(status, stamp, frame, options_.base_frame));
    }
  }
  if (output.joints && joint_state_publisher_) {
    joint_state_publisher_.publish(toJointState(*output.joints, origin_.stamp(output.joints->time),
                                                options_.left_wheel_joint,
                                                options_.right_wheel_joint));
  }
  if (output.prediction) {
    path_visualizer_.setPrediction(std::move(output.prediction->samples),
                                   origin_.stamp(output.prediction->time));
  }
  if (output.path_time) path_visualizer_.publish(origin_.stamp(*output.path_time));
  if (output.diagnostics) diagnostics_.publish(*output.diagnostics);
}

}  // namespace yamabico_leg
