#include "leg_node.h"

#include <pthread.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <sstream>

#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>

#include "robot_geometry.h"

namespace yamabico_leg {
namespace {

using SteadyClock = std::chrono::steady_clock;

// With a driven clock the control thread waits when this many messages are waiting to be
// published (a few seconds of robot time at 100 Hz): memory stays bounded at any realtime_factor.
constexpr std::size_t kDrivenPublishBacklog = 1000;
constexpr double kDrivenSlack = 1e-3;  // wall seconds

double secondsSince(SteadyClock::time_point start) {
  return std::chrono::duration<double>(SteadyClock::now() - start).count();
}

// A job on the control thread's callback queue.
class FunctionCallback : public ros::CallbackInterface {
 public:
  explicit FunctionCallback(std::function<void()> job) : job_(std::move(job)) {}
  CallResult call() override {
    job_();
    return Success;
  }

 private:
  std::function<void()> job_;
};

bool affectsQueue(core::Reply::Kind kind) {
  switch (kind) {
    case core::Reply::Kind::kAccepted:
    case core::Reply::Kind::kStarted:
    case core::Reply::Kind::kTerminated:
    case core::Reply::Kind::kCancelled:
    case core::Reply::Kind::kAborted:
      return true;
    default:
      return false;
  }
}

std_msgs::ColorRGBA color(float r, float g, float b, float a = 1.0f) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

// z only orders the layers in a top-down view: transient over steady over the arrows.
geometry_msgs::Point point(const core::PathSample& sample, double z = 0.0) {
  geometry_msgs::Point p;
  p.x = sample.x;
  p.y = sample.y;
  p.z = z;
  return p;
}

const char* kVariableList = "XX YY DD SS XXO YYO DDO SSO VL VR";

}  // namespace

// ---------------------------------------------------------------------------------------------
// PublishQueue

void PublishQueue::start() {
  std::lock_guard<std::mutex> lock(mutex_);
  stopping_ = false;
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "leg_publish");  // for top -H, perf, bench/node_bench.py
    run();
  });
}

void PublishQueue::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  drained_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void PublishQueue::push(std::function<void()> job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    jobs_.push_back(std::move(job));
    max_depth_ = std::max(max_depth_, jobs_.size() + running_);
  }
  unflushed_ = true;
}

void PublishQueue::flush() {
  if (!unflushed_) return;
  unflushed_ = false;
  wake_.notify_one();
}

void PublishQueue::waitBelow(std::size_t limit) {
  std::unique_lock<std::mutex> lock(mutex_);
  drained_.wait(lock, [&] { return stopping_ || jobs_.size() + running_ < limit; });
}

void PublishQueue::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
    if (jobs_.empty() && stopping_) return;
    std::deque<std::function<void()>> jobs;
    jobs.swap(jobs_);
    running_ = jobs.size();
    lock.unlock();
    for (auto& job : jobs) job();
    lock.lock();
    running_ = 0;
    drained_.notify_all();
  }
}

// ---------------------------------------------------------------------------------------------
// DriverTap

bool DriverTap::read(double time, core::WheelReading* reading, std::string* error) {
  if (!driver_->read(time, reading, error)) {
    fault_ = "read: " + *error;
    return false;
  }
  has_reading_ = true;
  last_reading_ = *reading;
  return true;
}

bool DriverTap::write(const core::WheelCommand& command, std::string* error) {
  if (!driver_->write(command, error)) {
    fault_ = "write: " + *error;
    return false;
  }
  return true;
}

std::optional<std::string> DriverTap::takeFault() {
  std::optional<std::string> fault;
  fault.swap(fault_);
  return fault;
}

// ---------------------------------------------------------------------------------------------
// LegNode: set-up

LegNode::LegNode(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh)
    : nh_(nh), private_nh_(private_nh) {}

LegNode::~LegNode() { stop(); }

bool LegNode::loadParameters(std::string* error) {
  LegNodeOptions& o = options_;
  ros::NodeHandle& p = private_nh_;
  const bool has_tread = p.hasParam("tread");
  const bool has_radius = p.hasParam("wheel_radius");
  p.param("tread", o.leg.tread, o.leg.tread);
  p.param("wheel_radius", o.leg.wheel_radius, o.leg.wheel_radius);
  p.param("left_wheel_joint", o.left_wheel_joint, o.left_wheel_joint);
  p.param("right_wheel_joint", o.right_wheel_joint, o.right_wheel_joint);
  p.param("max_wheel_speed", o.leg.max_wheel_speed, o.leg.max_wheel_speed);
  p.param("acceleration", o.leg.acceleration, o.leg.acceleration);
  std::string transient = core::transientModeName(o.leg.transient);
  p.param("transient", transient, transient);
  const auto mode = core::transientModeFromName(transient);
  if (!mode) {
    *error = "~transient must be 'synchronized' or 'independent', got '" + transient + "'";
    return false;
  }
  o.leg.transient = *mode;
  p.param("control_rate", o.leg.control_rate, o.leg.control_rate);
  int fifo_capacity = static_cast<int>(o.leg.fifo_capacity);
  p.param("fifo_capacity", fifo_capacity, fifo_capacity);
  if (fifo_capacity < 1) {
    *error = "~fifo_capacity must be >= 1, got " + std::to_string(fifo_capacity);
    return false;
  }
  o.leg.fifo_capacity = static_cast<std::size_t>(fifo_capacity);
  p.param("odom_rate", o.odom_rate, o.odom_rate);
  p.param("status_rate", o.status_rate, o.status_rate);
  p.param("odom_frame", o.odom_frame, o.odom_frame);
  p.param("base_frame", o.base_frame, o.base_frame);
  p.param("publish_tf", o.publish_tf, o.publish_tf);
  p.param("driver", o.driver, o.driver);
  p.param("path_rate", o.path_rate, o.path_rate);
  p.param("path_max_poses", o.path_max_poses, o.path_max_poses);
  p.param("prediction_horizon", o.prediction_horizon, o.prediction_horizon);
  p.param("prediction_step", o.prediction_step, o.prediction_step);
  p.param("prediction_min_interval", o.prediction_min_interval, o.prediction_min_interval);
  p.param("drive_clock", o.drive_clock, o.drive_clock);
  p.param("realtime_factor", o.realtime_factor, o.realtime_factor);
  p.param("request_timeout", o.request_timeout, o.request_timeout);
  for (auto [name, diagonal] : {std::make_pair("pose_covariance_diagonal", &o.pose_covariance),
                                std::make_pair("twist_covariance_diagonal", &o.twist_covariance)}) {
    std::vector<double> values;
    if (!p.getParam(name, values)) continue;
    if (values.size() != 6) {
      *error = std::string("~") + name + " must have 6 values (x y z roll pitch yaw), got " +
               std::to_string(values.size());
      return false;
    }
    std::copy(values.begin(), values.end(), diagonal->begin());
  }

  for (auto [name, value] :
       {std::make_pair("odom_rate", o.odom_rate), std::make_pair("status_rate", o.status_rate),
        std::make_pair("path_rate", o.path_rate),
        std::make_pair("realtime_factor", o.realtime_factor),
        std::make_pair("request_timeout", o.request_timeout),
        std::make_pair("prediction_step", o.prediction_step)}) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      *error = std::string("~") + name + " must be > 0, got " + std::to_string(value);
      return false;
    }
  }
  if (o.odom_frame.empty() || o.base_frame.empty() || o.odom_frame == o.base_frame) {
    *error = "~odom_frame and ~base_frame must be two different non-empty frame names";
    return false;
  }

  if (!has_tread || !has_radius) {
    std::string xml;
    std::string key = "robot_description";
    if (!nh_.getParam(key, xml)) {
      std::string found;
      if (nh_.searchParam("robot_description", found)) nh_.getParam(found, xml);
    }
    WheelGeometry geometry;
    std::string urdf_error;
    if (!wheelGeometryFromUrdf(xml, o.left_wheel_joint, o.right_wheel_joint, &geometry,
                               &urdf_error)) {
      *error = std::string(has_tread    ? "~wheel_radius"
                           : has_radius ? "~tread"
                                        : "~tread and "
                                          "~wheel_radius") +
               " not set, and the geometry cannot be read from robot_description: " + urdf_error;
      return false;
    }
    if (!has_tread) o.leg.tread = geometry.tread;
    if (!has_radius) o.leg.wheel_radius = geometry.wheel_radius;
    if (std::abs(geometry.left_radius - geometry.right_radius) > 1e-12) {
      ROS_WARN("robot_description: the wheels have different radii (%g, %g); using their mean",
               geometry.left_radius, geometry.right_radius);
    }
    ROS_INFO(
        "Geometry from robot_description: tread %.6g m (between '%s' and '%s'), wheel "
        "radius %.6g m",
        o.leg.tread, o.left_wheel_joint.c_str(), o.right_wheel_joint.c_str(), o.leg.wheel_radius);
  }
  const std::string problem = o.leg.validate();
  if (!problem.empty()) {
    *error = problem;
    return false;
  }
  period_ = o.leg.controlPeriod();
  return true;
}

bool LegNode::loadDriver(std::string* error) {
  try {
    loader_ = std::make_unique<pluginlib::ClassLoader<WheelDriver>>("yamabico_leg",
                                                                    "yamabico_leg::WheelDriver");
    driver_ = loader_->createInstance(options_.driver);
  } catch (const pluginlib::PluginlibException& e) {
    std::string declared;
    if (loader_) {
      for (const auto& name : loader_->getDeclaredClasses()) declared += " " + name;
    }
    *error = "cannot load the wheel driver ~driver '" + options_.driver +
             "' (declared:" + declared + "): " + e.what();
    return false;
  }
  driver_->setTimeOrigin(ros_origin_);
  ros::NodeHandle driver_nh(private_nh_, driver_->parameterNamespace());
  prediction_interval_ = options_.prediction_min_interval;
  std::string driver_error;
  if (!driver_->init(nh_, driver_nh, options_.leg, &driver_error)) {
    *error = "the wheel driver '" + options_.driver + "' failed to initialise: " + driver_error;
    return false;
  }
  tap_ = std::make_unique<DriverTap>(driver_.get());
  return true;
}

bool LegNode::start(std::string* error) {
  if (!loadParameters(error)) return false;

  if (ros::Time::isSimTime()) {
    if (options_.drive_clock) {
      clock_mode_ = ClockMode::kDriven;
      // A driven clock whose period is far shorter than a millisecond of wall time does not
      // sleep for less than that (a wake-up costs more than it buys): it runs up to 1 ms ahead of
      // its schedule, then waits. Slower clocks keep their exact schedule.
      batch_driven_ticks_ = period_ / options_.realtime_factor < 0.1 * kDrivenSlack;
      ros::WallTime now = ros::WallTime::now();
      ros_origin_ = ros::Time(now.sec, now.nsec);
      clock_publisher_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
      rosgraph_msgs::Clock clock;
      clock.clock = ros_origin_;
      clock_publisher_.publish(clock);
    } else {
      clock_mode_ = ClockMode::kSimulated;
      while (ros::ok() && !ros::Time::isValid()) {
        ROS_INFO_ONCE("use_sim_time is set: waiting for /clock (or set ~drive_clock true)");
        ros::WallDuration(0.01).sleep();
      }
      ros_origin_ = ros::Time::now();
    }
  } else {
    if (options_.drive_clock) {
      ROS_WARN("~drive_clock is set but /use_sim_time is not: running on wall time");
    }
    clock_mode_ = ClockMode::kWall;
    ros_origin_ = ros::Time::now();
  }
  if (!loadDriver(error)) return false;
  try {
    engine_ = std::make_unique<core::LegEngine>(options_.leg, tap_.get());
  } catch (const std::exception& e) {
    *error = std::string("bad leg parameters: ") + e.what();
    return false;
  }

  advertise();
  publish_queue_.start();
  // Engine time 0 is now (loading the plugin took a while).
  if (clock_mode_ != ClockMode::kDriven) ros_origin_ = ros::Time::now();
  driver_->setTimeOrigin(ros_origin_);
  wall_origin_ = SteadyClock::now();
  running_ = true;
  control_thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "leg_control");
    controlLoop();
  });

  const char* clock_names[] = {"wall (steady) clock", "simulated time (/clock)",
                               "simulated time, /clock driven by this node"};
  ROS_INFO(
      "leg_node: driver %s, tread %.4g m, wheel radius %.4g m, control %.4g Hz on %s%s, "
      "odom %.4g Hz, status %.4g Hz, frames %s -> %s%s",
      options_.driver.c_str(), options_.leg.tread, options_.leg.wheel_radius,
      options_.leg.control_rate, clock_names[static_cast<int>(clock_mode_)],
      clock_mode_ == ClockMode::kDriven ? (" x" + std::to_string(options_.realtime_factor)).c_str()
                                        : "",
      options_.odom_rate, options_.status_rate, options_.odom_frame.c_str(),
      options_.base_frame.c_str(), options_.publish_tf ? " (tf)" : " (no tf)");
  return true;
}

void LegNode::advertise() {
  // Replies must never be dropped: a deep publisher queue (roscpp drops the oldest message of a
  // subscriber link beyond it) and, for the subscriber, a deep queue too (see the README).
  reply_publisher_ = nh_.advertise<Reply>("leg/reply", 100000);
  status_publisher_ = nh_.advertise<LegStatus>("leg/status", 10);
  odom_publisher_ = nh_.advertise<nav_msgs::Odometry>("odom", 50);
  if (!driver_->providesJointStates()) {
    joint_state_publisher_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 50);
  }
  path_publisher_ = nh_.advertise<nav_msgs::Path>("leg/path", 1, true);
  marker_publisher_ = nh_.advertise<visualization_msgs::MarkerArray>("leg/markers", 10, true);
  if (options_.publish_tf) tf_broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();

  command_subscriber_ = nh_.subscribe("leg/command", 100000, &LegNode::commandCallback, this,
                                      ros::TransportHints().tcpNoDelay());
  command_text_subscriber_ = nh_.subscribe("leg/command_text", 10000, &LegNode::commandTextCallback,
                                           this, ros::TransportHints().tcpNoDelay());
  services_.push_back(nh_.advertiseService("leg/execute", &LegNode::executeService, this));
  services_.push_back(nh_.advertiseService("leg/get", &LegNode::getService, this));
  services_.push_back(nh_.advertiseService("leg/update", &LegNode::updateService, this));
  services_.push_back(nh_.advertiseService("leg/set", &LegNode::setService, this));
  services_.push_back(nh_.advertiseService("leg/reset", &LegNode::resetService, this));
  services_.push_back(nh_.advertiseService("leg/terminate", &LegNode::terminateService, this));
  services_.push_back(nh_.advertiseService("leg/cancel", &LegNode::cancelService, this));
  services_.push_back(
      private_nh_.advertiseService("loop_statistics", &LegNode::loopStatisticsService, this));
}

void LegNode::stop() {
  if (!running_.exchange(false)) return;
  if (control_thread_.joinable()) control_thread_.join();
  // The control thread is gone: the engine is ours. Every command still queued gets its final
  // reply before the node goes.
  const bool busy = engine_ && engine_->busy();
  if (busy) {
    engine_->abort("leg_node shutting down");
    flushReplies();
  }
  command_subscriber_.shutdown();
  command_text_subscriber_.shutdown();
  for (auto& service : services_) service.shutdown();
  publish_queue_.stop();
  // Let roscpp's transport threads deliver those last replies.
  if (busy && ros::ok()) ros::WallDuration(0.2).sleep();
  ROS_INFO(
      "leg_node: %lu ticks, %lu skipped in all; since %s: %s; longest prediction %.3f ms; "
      "publish queue depth max %zu",
      static_cast<unsigned long>(ticks_), static_cast<unsigned long>(skipped_ticks_),
      timing_reset_ ? "the last ~loop_statistics call" : "the start",
      timing_.summary(period_).c_str(), 1e3 * max_prediction_seconds_, publish_queue_.maxDepth());
}

// ---------------------------------------------------------------------------------------------
// Control thread

ros::Time LegNode::stamp(double engine_time) const {
  return ros_origin_ + ros::Duration(engine_time);
}

bool LegNode::waitForTick(double engine_time) {
  for (;;) {
    if (!running_ || !ros::ok()) return false;
    double remaining = 0.0;  // wall seconds
    switch (clock_mode_) {
      case ClockMode::kWall:
        remaining = engine_time - secondsSince(wall_origin_);
        break;
      case ClockMode::kDriven:
        remaining = engine_time / options_.realtime_factor - secondsSince(wall_origin_);
        break;
      case ClockMode::kSimulated:
        remaining = (stamp(engine_time) - ros::Time::now()).toSec() > 0.0 ? 0.001 : 0.0;
        break;
    }
    if (remaining <= 0.0 || (batch_driven_ticks_ && remaining < kDrivenSlack)) {
      // Due (or late): still run the requests that are ready, so that a loop with no slack (a
      // driven clock at a large realtime_factor) cannot starve them.
      control_queue_.callAvailable(ros::WallDuration(0.0));
      publish_queue_.flush();  // the replies of those requests
      return true;
    }
    control_queue_.callAvailable(ros::WallDuration(std::min(remaining, 0.05)));
    publish_queue_.flush();
  }
}

void LegNode::controlLoop() {
  uint64_t k = 0;
  while (running_) {
    const double t = static_cast<double>(k) * period_;
    if (!waitForTick(t)) break;
    // How late this tick starts, in engine seconds.
    double late = 0.0;
    switch (clock_mode_) {
      case ClockMode::kWall:
        late = secondsSince(wall_origin_) - t;
        break;
      case ClockMode::kDriven:
        late =
            (secondsSince(wall_origin_) - t / options_.realtime_factor) * options_.realtime_factor;
        break;
      case ClockMode::kSimulated:
        late = (ros::Time::now() - stamp(t)).toSec();
        break;
    }
    if (k > 0) timing_.lateness.add(late);
    if (late > 5.0 * period_ && k > 0) {
      if (clock_mode_ == ClockMode::kDriven) {
        // Our own clock: slow down instead of racing to catch up.
        wall_origin_ += std::chrono::duration_cast<SteadyClock::duration>(
            std::chrono::duration<double>(late / options_.realtime_factor));
      } else {
        const uint64_t now_k = static_cast<uint64_t>(std::floor((t + late) / period_));
        ROS_WARN_THROTTLE(5.0, "leg_node: control loop %.1f ms late; skipping %lu ticks",
                          1e3 * late, static_cast<unsigned long>(now_k - k));
        skipped_ticks_ += now_k - k;
        timing_.skipped += now_k - k;
        k = now_k;
        continue;
      }
    }
    if (clock_mode_ == ClockMode::kDriven) {
      // Our own clock may wait for the publisher thread: without this, a realtime_factor larger
      // than the machine can serve grows the queue of messages without bound.
      publish_queue_.waitBelow(kDrivenPublishBacklog);
      rosgraph_msgs::Clock clock;
      clock.clock = stamp(t);
      publish_queue_.push([this, clock] { clock_publisher_.publish(clock); });
    }
    tick(t);
    ++k;
  }
}

void LegNode::tick(double t) {
  const auto start = SteadyClock::now();
  engine_->tick(t);
  ++ticks_;
  if (auto fault = tap_->takeFault()) {
    if (!driver_faulted_) {
      ROS_ERROR(
          "leg_node: wheel driver fault (%s): the executing command is ABORTED, the "
          "queue CANCELLED and the wheels commanded to rest",
          fault->c_str());
    } else {
      ROS_ERROR_THROTTLE(5.0, "leg_node: wheel driver still faulty (%s)", fault->c_str());
    }
    driver_faulted_ = true;
  } else if (driver_faulted_) {
    ROS_INFO("leg_node: wheel driver works again");
    driver_faulted_ = false;
  }
  flushReplies();

  std::vector<core::PathSample> samples = engine_->takePathSamples();
  unsent_samples_.insert(unsent_samples_.end(), samples.begin(), samples.end());
  const double half = 0.5 * period_;
  if (t + half >= next_status_) {
    publishStatus(t);
    next_status_ += 1.0 / options_.status_rate;
    if (next_status_ <= t) next_status_ = t + 1.0 / options_.status_rate;
  }
  if (t + half >= next_odom_) {
    // The travelled path goes to the publisher thread with the odometry, not every tick.
    if (!unsent_samples_.empty()) {
      publish_queue_.push(
          [this, samples = std::move(unsent_samples_)] { addPathSamples(samples); });
      unsent_samples_.clear();
    }
    publishOdometry(t);
    next_odom_ += 1.0 / options_.odom_rate;
    if (next_odom_ <= t) next_odom_ = t + 1.0 / options_.odom_rate;
  }
  // The replies and the state of this tick go out now, not after a prediction of many commands.
  publish_queue_.flush();
  updatePrediction(t);
  if (t + half >= next_path_) {
    const ros::Time when = stamp(t);
    publish_queue_.push([this, when] { publishPathAndMarkers(when); });
    next_path_ += 1.0 / options_.path_rate;
    if (next_path_ <= t) next_path_ = t + 1.0 / options_.path_rate;
  }
  publish_queue_.flush();
  timing_.duration.add(secondsSince(start));
}

void LegNode::flushReplies() {
  for (const core::Reply& reply : engine_->takeReplies()) {
    if (affectsQueue(reply.kind)) prediction_dirty_ = true;
    publishReply(reply);
  }
}

void LegNode::publishReply(const core::Reply& reply) {
  Reply msg = toRos(reply, stamp(reply.time), options_.odom_frame);
  publish_queue_.push([this, msg = std::move(msg)] { reply_publisher_.publish(msg); });
}

void LegNode::publishStatus(double /*t*/) {
  LegStatus msg = toRos(engine_->status(), stamp(engine_->time()), options_.odom_frame);
  publish_queue_.push([this, msg = std::move(msg)] { status_publisher_.publish(msg); });
}

void LegNode::publishOdometry(double /*t*/) {
  const core::LegVariables& status = engine_->status();
  const ros::Time when = stamp(engine_->time());
  nav_msgs::Odometry odom =
      toOdometry(status, options_.leg.tread, when, options_.odom_frame, options_.base_frame,
                 options_.pose_covariance, options_.twist_covariance);
  std::optional<geometry_msgs::TransformStamped> transform;
  if (tf_broadcaster_) {
    transform = toTransform(status, when, options_.odom_frame, options_.base_frame);
  }
  std::optional<sensor_msgs::JointState> joints;
  if (joint_state_publisher_ && tap_->hasReading()) {
    joints = toJointState(tap_->lastReading(), stamp(tap_->lastReading().time),
                          options_.left_wheel_joint, options_.right_wheel_joint);
  }
  publish_queue_.push(
      [this, odom = std::move(odom), transform = std::move(transform), joints = std::move(joints)] {
        odom_publisher_.publish(odom);
        if (transform) tf_broadcaster_->sendTransform(*transform);
        if (joints) joint_state_publisher_.publish(*joints);
      });
}

void LegNode::updatePrediction(double t) {
  if (!prediction_dirty_ || t - last_prediction_ < prediction_interval_) return;
  prediction_dirty_ = false;
  last_prediction_ = t;
  const auto start = SteadyClock::now();
  std::vector<core::PathSample> prediction =
      engine_->busy() ? engine_->predictPath(options_.prediction_horizon, options_.prediction_step)
                      : std::vector<core::PathSample>{};
  const double seconds = secondsSince(start);
  max_prediction_seconds_ = std::max(max_prediction_seconds_, seconds);
  // The prediction runs on the control thread (it copies the live engine). When it takes longer
  // than a control period, predict less often so that the loop keeps its period.
  if (seconds > period_) {
    prediction_interval_ = std::min(10.0, 2.0 * std::max(prediction_interval_, seconds));
    ROS_WARN_THROTTLE(10.0,
                      "leg_node: predicting the path took %.1f ms (control period %.1f ms);"
                      " predicting at most every %.2f s",
                      1e3 * seconds, 1e3 * period_, prediction_interval_);
  } else {
    prediction_interval_ = options_.prediction_min_interval;
  }
  if (prediction.empty() && prediction_empty_) return;
  prediction_empty_ = prediction.empty();
  const ros::Time when = stamp(t);
  publish_queue_.push([this, prediction = std::move(prediction), when]() mutable {
    setPrediction(std::move(prediction), when);
  });
}

// ---------------------------------------------------------------------------------------------
// Requests

void LegNode::post(std::function<void()> job) {
  control_queue_.addCallback(boost::make_shared<FunctionCallback>(std::move(job)));
}

bool LegNode::call(const std::function<void()>& job, std::string* error) {
  // 0: waiting, 1: taken by the loop, 2: given up by the caller (the loop then skips it).
  struct Pending {
    std::atomic<int> phase{0};
    std::promise<void> done;
  };
  auto pending = std::make_shared<Pending>();
  std::future<void> done = pending->done.get_future();
  post([pending, job] {
    int waiting = 0;
    if (!pending->phase.compare_exchange_strong(waiting, 1)) return;
    job();
    pending->done.set_value();
  });
  const auto timeout = std::chrono::duration<double>(options_.request_timeout);
  if (done.wait_for(timeout) == std::future_status::ready) return true;
  int waiting = 0;
  if (pending->phase.compare_exchange_strong(waiting, 2)) {
    *error = "the control loop did not take the request within " +
             std::to_string(options_.request_timeout) + " s; nothing was done";
    return false;
  }
  done.wait();  // taken just now: it finishes quickly
  return true;
}

core::ExecuteResult LegNode::executeControl(const core::ControlCommand& command) {
  core::ExecuteResult result;
  std::string error;
  if (!call(
          [this, &command, &result] {
            result = engine_->execute(command);
            if (command.kind == core::ControlCommand::Kind::kUpdate ||
                command.kind == core::ControlCommand::Kind::kTerminate ||
                command.kind == core::ControlCommand::Kind::kCancel) {
              prediction_dirty_ = true;
            }
            flushReplies();
          },
          &error)) {
    result.success = false;
    result.message = error;
  }
  return result;
}

void LegNode::commandCallback(const MotionCommand::ConstPtr& msg) {
  core::MotionCommand command;
  std::string error;
  if (!fromRos(*msg, &command, &error)) {
    ROS_WARN("leg/command rejected: %s", error.c_str());
    post([this, tag = msg->tag, error] {
      core::Reply reply;
      reply.kind = core::Reply::Kind::kError;
      reply.tag = tag;
      reply.detail = "leg/command: " + error;
      reply.time = engine_->time();
      reply.status = engine_->status();
      publishReply(reply);
    });
    return;
  }
  post([this, command = std::move(command)] {
    const core::ExecuteResult result = engine_->execute(command);
    if (!result.success) ROS_WARN("leg/command rejected: %s", result.message.c_str());
    flushReplies();
  });
}

void LegNode::commandTextCallback(const std_msgs::String::ConstPtr& msg) {
  post([this, msg] {
    const core::ExecuteResult result = engine_->execute(std::string_view(msg->data));
    if (!result.success) ROS_WARN("leg/command_text rejected: %s", result.message.c_str());
    flushReplies();
  });
}

bool LegNode::executeService(Execute::Request& request, Execute::Response& response) {
  core::ExecuteResult result;
  std::string error;
  if (!call(
          [this, &request, &result] {
            result = engine_->execute(std::string_view(request.text));
            flushReplies();
          },
          &error)) {
    result.success = false;
    result.message = error;
  }
  response.success = result.success;
  response.message = result.message;
  response.ids = result.ids;
  response.values = result.values;
  return true;
}

bool LegNode::getService(Get::Request& request, Get::Response& response) {
  const auto variable = core::variableFromName(request.variable);
  if (!variable) {
    response.success = false;
    response.message =
        "unknown variable '" + request.variable + "'; expected one of " + kVariableList;
    return true;
  }
  core::ControlCommand command;
  command.kind = core::ControlCommand::Kind::kGet;
  command.variable = *variable;
  const core::ExecuteResult result = executeControl(command);
  response.success = result.success && !result.values.empty();
  response.value = result.values.empty() ? 0.0 : result.values.front();
  response.message = result.success ? core::variableName(*variable) : result.message;
  return true;
}

bool LegNode::updateService(Update::Request& request, Update::Response& response) {
  const auto variable = core::variableFromName(request.variable);
  if (!variable || !core::isUpdatable(*variable)) {
    response.success = false;
    response.message = "update: '" + request.variable +
                       "' is not an updatable variable; expected one of XX YY DD SS";
    return true;
  }
  core::ControlCommand command;
  command.kind = core::ControlCommand::Kind::kUpdate;
  command.variable = *variable;
  command.value = request.value;
  const core::ExecuteResult result = executeControl(command);
  response.success = result.success;
  response.message = result.message;
  return true;
}

bool LegNode::setService(SetInterval::Request& request, SetInterval::Response& response) {
  const auto interval = core::intervalFromName(request.interval);
  if (!interval) {
    response.success = false;
    response.message = "set: unknown interval '" + request.interval + "'; expected SSI or DDI";
    return true;
  }
  core::ControlCommand command;
  command.kind = core::ControlCommand::Kind::kSet;
  command.interval = *interval;
  command.value = request.value;
  const core::ExecuteResult result = executeControl(command);
  response.success = result.success;
  response.message = result.message;
  return true;
}

bool LegNode::resetService(ResetInterval::Request& request, ResetInterval::Response& response) {
  const auto interval = core::intervalFromName(request.interval);
  if (!interval) {
    response.success = false;
    response.message = "reset: unknown interval '" + request.interval + "'; expected SSI or DDI";
    return true;
  }
  core::ControlCommand command;
  command.kind = core::ControlCommand::Kind::kReset;
  command.interval = *interval;
  const core::ExecuteResult result = executeControl(command);
  response.success = result.success;
  response.message = result.message;
  return true;
}

bool LegNode::terminateService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
  core::ControlCommand command;
  command.kind = core::ControlCommand::Kind::kTerminate;
  const core::ExecuteResult result = executeControl(command);
  response.success = result.success;
  response.message = result.message;
  return true;
}

bool LegNode::cancelService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
  core::ControlCommand command;
  command.kind = core::ControlCommand::Kind::kCancel;
  const core::ExecuteResult result = executeControl(command);
  response.success = result.success;
  response.message = result.message;
  return true;
}

bool LegNode::loopStatisticsService(std_srvs::Trigger::Request& /*request*/,
                                    std_srvs::Trigger::Response& response) {
  std::string error;
  response.success = call(
      [this, &response] {
        response.message = timing_.summary(period_);
        timing_.reset();
        timing_reset_ = true;
      },
      &error);
  if (!response.success) response.message = error;
  return true;
}

// ---------------------------------------------------------------------------------------------
// Publish thread: travelled path, prediction, markers

void LegNode::addPathSamples(const std::vector<core::PathSample>& samples) {
  for (const core::PathSample& sample : samples) {
    if (!travelled_.empty()) {
      const core::PathSample& last = travelled_.back();
      const bool keep = sample.command_start || sample.transient != last.transient ||
                        std::hypot(sample.x - last.x, sample.y - last.y) > 0.005 ||
                        std::abs(sample.theta - last.theta) > 0.02;
      if (!keep) continue;
    }
    travelled_.push_back(sample);
  }
  while (travelled_.size() > static_cast<std::size_t>(std::max(options_.path_max_poses, 2))) {
    travelled_.pop_front();
  }
}

void LegNode::publishPathAndMarkers(const ros::Time& when) {
  if (path_publisher_.getNumSubscribers() > 0) {
    nav_msgs::Path path;
    path.header.stamp = when;
    path.header.frame_id = options_.odom_frame;
    path.poses.reserve(travelled_.size());
    for (const core::PathSample& sample : travelled_) {
      path.poses.push_back(toPoseStamped(sample, stamp(sample.time), options_.odom_frame));
    }
    path_publisher_.publish(path);
  }
  if (marker_publisher_.getNumSubscribers() > 0) marker_publisher_.publish(buildMarkers(when));
}

void LegNode::setPrediction(std::vector<core::PathSample> prediction, const ros::Time& when) {
  predicted_ = std::move(prediction);
  // Latched: a later subscriber gets the next path_rate publication.
  if (marker_publisher_.getNumSubscribers() > 0) marker_publisher_.publish(buildMarkers(when));
}

visualization_msgs::MarkerArray LegNode::buildMarkers(const ros::Time& when) const {
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear;
  clear.header.frame_id = options_.odom_frame;
  clear.header.stamp = when;
  clear.action = visualization_msgs::Marker::DELETEALL;
  array.markers.push_back(clear);

  auto base = [&](const std::string& ns, int id, int type) {
    visualization_msgs::Marker m;
    m.header.frame_id = options_.odom_frame;
    m.header.stamp = when;
    m.ns = ns;
    m.id = id;
    m.type = type;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    return m;
  };
  auto arrow = [&](const std::string& ns, int id, const core::PathSample& s,
                   const std_msgs::ColorRGBA& c) {
    visualization_msgs::Marker m = base(ns, id, visualization_msgs::Marker::ARROW);
    m.pose = toPoseStamped(s, when, options_.odom_frame).pose;
    m.scale.x = 0.2;   // length
    m.scale.y = 0.07;  // width: wider than the path line, so it shows beside it
    m.scale.z = 0.07;
    m.color = c;
    return m;
  };

  visualization_msgs::Marker steady =
      base("travelled_steady", 0, visualization_msgs::Marker::LINE_LIST);
  visualization_msgs::Marker transient =
      base("travelled_transient", 0, visualization_msgs::Marker::LINE_LIST);
  steady.scale.x = transient.scale.x = 0.03;
  steady.color = color(0.15f, 0.45f, 1.0f);
  transient.color = color(1.0f, 0.45f, 0.0f);
  int arrows = 0;
  for (std::size_t i = 0; i < travelled_.size(); ++i) {
    const core::PathSample& s = travelled_[i];
    if (s.command_start) {
      array.markers.push_back(arrow("command_starts", arrows++, s, color(0.2f, 0.9f, 0.2f)));
    }
    if (i + 1 < travelled_.size()) {
      visualization_msgs::Marker& line = s.transient ? transient : steady;
      const double z = s.transient ? 0.05 : 0.045;  // above the arrows (head radius 0.035)
      line.points.push_back(point(s, z));
      line.points.push_back(point(travelled_[i + 1], z));
    }
  }
  if (!steady.points.empty()) array.markers.push_back(steady);
  if (!transient.points.empty()) array.markers.push_back(transient);

  if (predicted_.size() >= 2) {
    visualization_msgs::Marker line = base("predicted", 0, visualization_msgs::Marker::LINE_STRIP);
    line.scale.x = 0.015;
    line.color = color(0.8f, 0.2f, 0.85f, 0.8f);
    for (const core::PathSample& s : predicted_) line.points.push_back(point(s, 0.04));
    array.markers.push_back(line);
    int predicted_arrows = 0;
    for (const core::PathSample& s : predicted_) {
      if (s.command_start) {
        array.markers.push_back(
            arrow("predicted_starts", predicted_arrows++, s, color(0.8f, 0.2f, 0.85f, 0.6f)));
      }
    }
  }
  return array;
}

}  // namespace yamabico_leg
