// LegNode: leg_node's wiring (README, "ROS interface" and "Time, threads and faults"). It loads
// the NodeOptions, builds the units below, connects them and starts and stops their threads:
//
//   spinner threads  LegInterface   topic and service callbacks -> ControlLoop::post() / call()
//   control thread   ControlLoop    the only owner of engine and driver; ticks on its LoopClock
//                    --- TickOutputQueue (HandoffQueue<TickOutput>) --->
//   publish thread   LegPublishers  messages, tf, /clock; PathVisualizer: leg/path, leg/markers
//   spinner threads  SequenceActionServer  leg/sequence goals -> ControlLoop::call() / post();
//   publish thread                         every published reply -> its goals' feedback, results
//   spinner threads  LegReconfigure dynamic_reconfigure -> ControlLoop::call(), LegPublishers
//   master_watch     MasterWatch    re-registers topics and services after a master restart
//
// Classes: LegNode. Threads: the main thread only (start(), stop(), the destructor).
#pragma once

#include <memory>
#include <string>

#include <ros/node_handle.h>

#include "control_loop.h"
#include "leg_interface.h"
#include "leg_publishers.h"
#include "leg_reconfigure.h"
#include "master_watch.h"
#include "node_options.h"
#include "sequence_action_server.h"
#include "tick_output.h"

namespace yamabico_leg {

class LegNode {
 public:
  LegNode(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh);
  ~LegNode();
  LegNode(const LegNode&) = delete;
  LegNode& operator=(const LegNode&) = delete;

  // Reads the parameters, loads the driver, builds the engine, advertises the interface and
  // starts the threads. False and `error` (to be logged) on any failure.
  bool start(std::string* error);
  // Stops the control loop (ABORTing what still runs, so that every command gets its final
  // reply), then the interface, then flushes the publish queue.
  void stop();

  const NodeOptions& options() const { return options_; }

 private:
  ros::NodeHandle nh_;
  ros::NodeHandle private_nh_;
  NodeOptions options_;
  bool started_ = false;
  // Declared in the order they are built; destroyed in reverse (the interface first, so that no
  // callback reaches a loop that is gone).
  std::unique_ptr<ControlLoop> control_loop_;
  std::unique_ptr<LegPublishers> publishers_;
  TickOutputQueue publish_queue_;
  std::unique_ptr<LegInterface> interface_;
  std::unique_ptr<SequenceActionServer> sequence_;  // leg/sequence (doc/contract.md 7.4)
  std::unique_ptr<LegReconfigure> reconfigure_;     // after the control loop starts
  MasterWatch master_watch_;
};

}  // namespace yamabico_leg
