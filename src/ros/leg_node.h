// leg_node: the ROS interface of SPEC 5 around the core's LegEngine.
//
// Threads (DESIGN "Threads in the node"):
// - the control thread owns the engine and the driver. It ticks the engine on an ideal schedule
//   (k * period: steady wall clock, simulated time, or a /clock it drives itself) and, between
//   ticks, runs the requests that services and topic callbacks post to its callback queue (a
//   mutex-guarded queue that wakes it at once). It never publishes itself.
// - the publish thread drains a queue of messages built by the control thread and publishes them
//   (replies, status, odom, tf, joint_states, /clock) and keeps the travelled path for leg/path
//   and leg/markers. A slow subscriber can therefore never hold up the control loop.
// - the spinner threads (the global callback queue) run the service and topic callbacks; a
//   service waits for the control thread's answer with a timeout.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nav_msgs/Path.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>
#include <pluginlib/class_loader.hpp>

#include "loop_timing.h"
#include "message_conversions.h"
#include "yamabico_leg/Execute.h"
#include "yamabico_leg/Get.h"
#include "yamabico_leg/MotionCommand.h"
#include "yamabico_leg/ResetInterval.h"
#include "yamabico_leg/SetInterval.h"
#include "yamabico_leg/Update.h"
#include "yamabico_leg/core/leg_engine.h"
#include "yamabico_leg/wheel_driver.h"

namespace yamabico_leg {

// A FIFO of jobs run by one thread (as realtime_tools' RealtimePublisher does for one topic).
// One producer (the control thread) pushes the jobs of a tick and then flushes: the thread is
// woken once per tick at most, not once per message (wake-ups are most of the node's CPU).
class PublishQueue {
 public:
  PublishQueue() = default;
  ~PublishQueue() { stop(); }
  void start();
  // Runs the jobs already queued, then ends the thread.
  void stop();
  // Queues a job; it runs after the next flush() (or earlier, if the thread is already awake).
  void push(std::function<void()> job);
  // Wakes the thread if jobs were pushed since the last flush. Producer thread only.
  void flush();
  // Blocks until fewer than `limit` jobs are waiting or running, or the queue stops: back
  // pressure for a producer that may slow down (the node driving its own clock).
  void waitBelow(std::size_t limit);
  std::size_t maxDepth() const { return max_depth_; }

 private:
  void run();
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable drained_;
  std::deque<std::function<void()>> jobs_;
  std::size_t running_ = 0;  // jobs taken by the thread and not finished yet
  bool unflushed_ = false;   // producer side: pushed since the last flush()
  bool stopping_ = false;
  std::thread thread_;
  std::size_t max_depth_ = 0;
};

// Forwards to the plugin and keeps what the engine read and wrote (for joint_states and for
// logging driver faults). Used by the control thread only.
class DriverTap : public core::WheelInterface {
 public:
  explicit DriverTap(WheelDriver* driver) : driver_(driver) {}
  bool read(double time, core::WheelReading* reading, std::string* error) override;
  bool write(const core::WheelCommand& command, std::string* error) override;

  bool hasReading() const { return has_reading_; }
  const core::WheelReading& lastReading() const { return last_reading_; }
  // The fault of the last read or write, cleared by takeFault().
  std::optional<std::string> takeFault();

 private:
  WheelDriver* driver_;
  bool has_reading_ = false;
  core::WheelReading last_reading_;
  std::optional<std::string> fault_;
};

struct LegNodeOptions {
  core::LegParameters leg;
  std::string left_wheel_joint = "left_wheel_joint";
  std::string right_wheel_joint = "right_wheel_joint";
  double odom_rate = 50.0;
  double status_rate = 20.0;
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  bool publish_tf = true;
  std::string driver = "yamabico_leg/KinematicSimulator";
  CovarianceDiagonal pose_covariance{{1e-3, 1e-3, 1e6, 1e6, 1e6, 1e-3}};
  CovarianceDiagonal twist_covariance{{1e-3, 1e-3, 1e6, 1e6, 1e6, 1e-3}};
  // Visualisation (extensions of SPEC 5, documented in the README).
  double path_rate = 2.0;                // Hz, leg/path and leg/markers
  int path_max_poses = 20000;            // travelled path kept (oldest dropped)
  double prediction_horizon = 60.0;      // s, predicted path of the queue
  double prediction_step = 0.05;         // s
  double prediction_min_interval = 0.2;  // s of robot time between two predictions
  // Time.
  bool drive_clock = false;      // with use_sim_time: publish /clock ourselves
  double realtime_factor = 1.0;  // simulated seconds per wall second when driving /clock
  double request_timeout = 2.0;  // s (wall) a service waits for the control loop
};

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
  // reply), flushes the publish queue.
  void stop();

  const LegNodeOptions& options() const { return options_; }

 private:
  enum class ClockMode { kWall, kSimulated, kDriven };

  bool loadParameters(std::string* error);
  bool loadDriver(std::string* error);
  void advertise();

  // Control thread.
  void controlLoop();
  bool waitForTick(double engine_time);  // false when stopping
  void tick(double engine_time);
  void flushReplies();
  void publishReply(const core::Reply& reply);
  void publishStatus(double engine_time);
  void publishOdometry(double engine_time);
  void updatePrediction(double engine_time);
  ros::Time stamp(double engine_time) const;

  // Requests handed to the control thread.
  void post(std::function<void()> job);
  // Runs `job` on the control thread and waits for it (up to request_timeout). False and `error`
  // when the loop did not take it in time (the job then never runs).
  bool call(const std::function<void()>& job, std::string* error);

  // ROS callbacks (spinner threads).
  void commandCallback(const MotionCommand::ConstPtr& msg);
  void commandTextCallback(const std_msgs::String::ConstPtr& msg);
  bool executeService(Execute::Request& request, Execute::Response& response);
  bool getService(Get::Request& request, Get::Response& response);
  bool updateService(Update::Request& request, Update::Response& response);
  bool setService(SetInterval::Request& request, SetInterval::Response& response);
  bool resetService(ResetInterval::Request& request, ResetInterval::Response& response);
  bool terminateService(std_srvs::Trigger::Request& request, std_srvs::Trigger::Response& response);
  bool cancelService(std_srvs::Trigger::Request& request, std_srvs::Trigger::Response& response);
  // Node-private (not SPEC): the loop statistics since the start or the previous call, then
  // counting starts again (bench/node_bench.py measures windows with it).
  bool loopStatisticsService(std_srvs::Trigger::Request& request,
                             std_srvs::Trigger::Response& response);
  // Runs a control command on the loop; the result's message on failure.
  core::ExecuteResult executeControl(const core::ControlCommand& command);

  // Publish thread: the travelled path and the markers.
  void addPathSamples(const std::vector<core::PathSample>& samples);
  void publishPathAndMarkers(const ros::Time& stamp);
  void setPrediction(std::vector<core::PathSample> prediction, const ros::Time& stamp);
  visualization_msgs::MarkerArray buildMarkers(const ros::Time& stamp) const;

  ros::NodeHandle nh_;
  ros::NodeHandle private_nh_;
  LegNodeOptions options_;

  // Driver and engine (control thread only, after start()).
  std::unique_ptr<pluginlib::ClassLoader<WheelDriver>> loader_;
  boost::shared_ptr<WheelDriver> driver_;
  std::unique_ptr<DriverTap> tap_;
  std::unique_ptr<core::LegEngine> engine_;
  bool driver_faulted_ = false;

  // Time.
  ClockMode clock_mode_ = ClockMode::kWall;
  bool batch_driven_ticks_ = false;                    // driven clock: see start()
  ros::Time ros_origin_;                               // ROS time of engine time 0
  std::chrono::steady_clock::time_point wall_origin_;  // steady time of engine time 0
  double period_ = 0.01;
  double next_status_ = 0.0;
  double next_odom_ = 0.0;
  double next_path_ = 0.0;
  bool prediction_dirty_ = true;
  double last_prediction_ = -1e9;
  double prediction_interval_ = 0.2;  // s of robot time; grows when predictions are slow
  bool prediction_empty_ = true;

  // Loop statistics (control thread; read after stop()).
  uint64_t ticks_ = 0;
  uint64_t skipped_ticks_ = 0;  // since start (timing_ counts since its last reset)
  double max_prediction_seconds_ = 0.0;
  LoopTiming timing_;  // lateness and duration of every tick
  bool timing_reset_ = false;

  // Threads.
  ros::CallbackQueue control_queue_;
  std::thread control_thread_;
  std::atomic<bool> running_{false};
  PublishQueue publish_queue_;

  // Publish thread state.
  std::deque<core::PathSample> travelled_;
  std::vector<core::PathSample> unsent_samples_;  // control thread: not yet handed to travelled_
  std::vector<core::PathSample> predicted_;

  // ROS interface.
  ros::Publisher status_publisher_;
  ros::Publisher reply_publisher_;
  ros::Publisher odom_publisher_;
  ros::Publisher joint_state_publisher_;
  ros::Publisher path_publisher_;
  ros::Publisher marker_publisher_;
  ros::Publisher clock_publisher_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_broadcaster_;
  ros::Subscriber command_subscriber_;
  ros::Subscriber command_text_subscriber_;
  std::vector<ros::ServiceServer> services_;
};

}  // namespace yamabico_leg
