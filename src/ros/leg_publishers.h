// LegPublishers: one TickOutput to messages (README, "Topics"): /clock of a driven clock,
// leg/reply, leg/status, odom, the odom -> base transform, joint_states, through its
// PathVisualizer leg/path and leg/markers, and through its LegDiagnostics /diagnostics. A slow
// subscriber holds up this thread only, never the control loop.
//
// Classes: LegPublishers. Threads: built (advertising every topic) on the main thread, which
// also sets the first time origin before the publish thread starts; publish() on the publish thread
// (`leg_publish`, the consumer of the TickOutputQueue) only; setPublishTf() from any thread.
#pragma once

#include <atomic>
#include <functional>
#include <memory>

#include <ros/node_handle.h>
#include <ros/publisher.h>
#include <tf2_ros/transform_broadcaster.h>

#include "leg_diagnostics.h"
#include "node_options.h"
#include "path_visualizer.h"
#include "reply_history.h"
#include "tick_output.h"
#include "time_origin.h"

namespace yamabico_leg {

class LegPublishers {
 public:
  // `clock_publisher`: /clock of a driven clock (empty otherwise). joint_states is advertised
  // unless the driver publishes them itself. `private_nh`: the node's (or nodelet's) private
  // namespace, never "~" (in a nodelet manager that is the manager's).
  LegPublishers(ros::NodeHandle& nh, const ros::NodeHandle& private_nh, const NodeOptions& options,
                bool publish_joint_states, const ros::Publisher& clock_publisher);

  // Main thread, before the publish thread starts; then the publish thread, when a TickOutput
  // brings a new origin (ROS time jumped back).
  void setTimeOrigin(const TimeOrigin& origin);

  // Publish thread: every message of `output`, in the order of its fields.
  void publish(TickOutput& output);
  // Any thread (runtime settings, doc/contract.md 7.3): broadcast odom -> base from the next
  // odometry on, or not.
  void setPublishTf(bool enabled);
  // Any thread: the replies published, for leg/replies (doc/contract.md 7.7).
  const ReplyHistory& replyHistory() const { return reply_history_; }
  // Main thread, before the publish thread starts: `listener` is called on the publish thread
  // with every reply as it is published (seq order, none missed: leg/sequence, doc/contract.md
  // 7.4, 7.7).
  void setReplyListener(std::function<void(const Reply&)> listener) {
    reply_listener_ = std::move(listener);
  }
  // Any thread: the predicted path has a consumer (a leg/markers subscriber).
  bool predictionWanted() const { return path_visualizer_.markersWanted(); }

 private:
  const NodeOptions& options_;
  std::atomic<bool> publish_tf_;
  TimeOrigin origin_;
  ros::Publisher clock_publisher_;
  ros::Publisher reply_publisher_;
  ros::Publisher status_publisher_;
  ros::Publisher odom_publisher_;
  ros::Publisher joint_state_publisher_;
  uint64_t reply_seq_ = 0;  // publish thread: the seq of the last reply published
  ReplyHistory reply_history_;
  std::function<void(const Reply&)> reply_listener_;  // set before the publish thread starts
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_broadcaster_;  // publish thread (once made)
  PathVisualizer path_visualizer_;
  LegDiagnostics diagnostics_;
};

}  // namespace yamabico_leg
