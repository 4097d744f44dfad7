// leg_node: the leg subsystem behind the ROS interface of SPEC 5.
#include <csignal>

#include <ros/ros.h>

#include "leg_node.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  // Our own SIGINT handler: the node stops (and sends the final replies of what is still queued)
  // while ROS is still up, then ROS shuts down.
  ros::init(argc, argv, "leg_node", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  ros::AsyncSpinner spinner(2);  // services and topic callbacks; /clock with use_sim_time
  spinner.start();
  yamabico_leg::LegNode node{ros::NodeHandle(), ros::NodeHandle("~")};
  std::string error;
  if (!node.start(&error)) {
    // Give /rosout a moment to connect so that the error reaches rosout_agg and rqt_console too,
    // not only this process's output.
    ros::WallDuration(1.0).sleep();
    ROS_FATAL("leg_node: %s", error.c_str());
    ros::WallDuration(0.5).sleep();
    ros::shutdown();
    return 1;
  }
  while (!g_stop && ros::ok()) ros::WallDuration(0.05).sleep();
  node.stop();
  ros::shutdown();
  return 0;
}
