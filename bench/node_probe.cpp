// The brain (and, for `latency`, the wheels) of the leg_node benchmarks (bench/node_bench.py):
// talks to one or more leg_nodes through their public interface only and prints one JSON object
// of raw measurements on stdout. Times are taken on the steady clock at the moment a message is
// published or its callback runs (TCP_NODELAY subscribers, two spinner threads).
//
//   node_probe latency  NS TRIALS PERIOD   latency of a command text to its STARTED reply and, with
//                                          the JointTopicDriver, to the first changed set-point
//   node_probe drive    SECONDS WINDOWS NS...  keep every robot moving (a queue of turns and
//                                          spins) for WINDOWS windows of SECONDS back to back;
//                                          per window: leg/status, odom and tf counted, and each
//                                          node's ~loop_statistics
//   node_probe realtime NS SIM_SECONDS     simulated seconds per wall second of one robot
//   node_probe load MANAGER TYPE NS...     loads a nodelet of TYPE named NS/leg_node per NS into
//                                          the nodelet manager MANAGER (its load_nodelet service)
//   node_probe unload MANAGER NS...        unloads them again (each logs its loop summary)
//   node_probe baseline RATE SECONDS       no ROS: the CPU of one thread that only sleeps to RATE
//   Hz
//                                          deadlines (what a wake-up costs on this machine)
//
// NS is a namespace ("/" or "/robot3"). The process's own CPU is the caller's business.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nav_msgs/Odometry.h>
#include <nodelet/NodeletLoad.h>
#include <nodelet/NodeletUnload.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <tf2_msgs/TFMessage.h>

#include "yamabico_leg/LegStatus.h"
#include "yamabico_leg/Reply.h"

namespace {

using Clock = std::chrono::steady_clock;

double secondsBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

std::string join(const std::vector<double>& values) {
  std::ostringstream os;
  os.precision(9);
  os << "[";
  for (std::size_t i = 0; i < values.size(); ++i) os << (i ? "," : "") << values[i];
  os << "]";
  return os.str();
}

bool isFinal(uint8_t kind) {
  using yamabico_leg::Reply;
  return kind == Reply::TERMINATED || kind == Reply::CANCELLED || kind == Reply::ABORTED;
}

struct TimedReply {
  Clock::time_point arrival;
  yamabico_leg::Reply reply;
};

// One robot: its reply stream, message counts and the command publisher.
class Robot {
 public:
  explicit Robot(const std::string& ns) : nh_(ns) {
    const auto hints = ros::TransportHints().tcpNoDelay();
    replies_sub_ = nh_.subscribe("leg/reply", 100000, &Robot::onReply, this, hints);
    status_sub_ = nh_.subscribe<yamabico_leg::LegStatus>(
        "leg/status", 1000, [this](const yamabico_leg::LegStatus::ConstPtr&) { ++statuses; },
        ros::VoidConstPtr(), hints);
    odom_sub_ = nh_.subscribe<nav_msgs::Odometry>(
        "odom", 1000, [this](const nav_msgs::Odometry::ConstPtr&) { ++odometries; },
        ros::VoidConstPtr(), hints);
    text_pub_ = nh_.advertise<std_msgs::String>("leg/command_text", 100, true);
    statistics_ = nh_.serviceClient<std_srvs::Trigger>("leg_node/loop_statistics");
  }

  // The node's loop statistics since the previous call (and its counting starts again).
  std::string loopStatistics() {
    std_srvs::Trigger call;
    if (!statistics_.call(call) || !call.response.success) return "";
    return call.response.message;
  }

  bool waitConnected(double timeout) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout);
    while (Clock::now() < deadline && ros::ok()) {
      if (replies_sub_.getNumPublishers() > 0 && text_pub_.getNumSubscribers() > 0 &&
          status_sub_.getNumPublishers() > 0 && odom_sub_.getNumPublishers() > 0) {
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  Clock::time_point send(const std::string& text) {
    std_msgs::String msg;
    msg.data = text;
    const Clock::time_point now = Clock::now();
    text_pub_.publish(msg);
    return now;
  }

  // Waits until pred(replies) holds (under the lock); false on timeout.
  bool waitFor(const std::function<bool(const std::vector<TimedReply>&)>& pred, double timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, std::chrono::duration<double>(timeout), [&] {
      return pred(replies_) || !ros::ok();
    }) && ros::ok();
  }

  std::vector<TimedReply> replies() {
    std::lock_guard<std::mutex> lock(mutex_);
    return replies_;
  }
  std::size_t replyCount() {
    std::lock_guard<std::mutex> lock(mutex_);
    return replies_.size();
  }

  std::atomic<uint64_t> statuses{0};
  std::atomic<uint64_t> odometries{0};

 private:
  void onReply(const yamabico_leg::Reply::ConstPtr& msg) {
    const Clock::time_point now = Clock::now();
    std::lock_guard<std::mutex> lock(mutex_);
    replies_.push_back({now, *msg});
    changed_.notify_all();
  }

  ros::NodeHandle nh_;
  ros::Subscriber replies_sub_, status_sub_, odom_sub_;
  ros::Publisher text_pub_;
  ros::ServiceClient statistics_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<TimedReply> replies_;
};

// The wheels of a JointTopicDriver leg: takes the velocity set-points (rad/s), integrates the
// joint angles as if the wheels followed them at once, and publishes sensor_msgs/JointState at
// 500 Hz. Records when each set-point arrived.
class LoopbackWheels {
 public:
  explicit LoopbackWheels(const std::string& ns) : nh_(ns) {
    const auto hints = ros::TransportHints().tcpNoDelay();
    left_sub_ = nh_.subscribe<std_msgs::Float64>(
        "left_wheel_velocity_controller/command", 1000,
        [this](const std_msgs::Float64::ConstPtr& m) { onCommand(0, m->data); },
        ros::VoidConstPtr(), hints);
    right_sub_ = nh_.subscribe<std_msgs::Float64>(
        "right_wheel_velocity_controller/command", 1000,
        [this](const std_msgs::Float64::ConstPtr& m) { onCommand(1, m->data); },
        ros::VoidConstPtr(), hints);
    states_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
    thread_ = std::thread([this] { publishLoop(); });
  }
  ~LoopbackWheels() {
    running_ = false;
    thread_.join();
  }

  bool connected() const {
    return left_sub_.getNumPublishers() > 0 && right_sub_.getNumPublishers() > 0;
  }

  // The arrival of the first set-point after `since` whose value differs from `from`.
  bool firstChange(Clock::time_point since, double from, Clock::time_point* when) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [arrival, value] : arrivals_) {
      if (arrival >= since && std::abs(value - from) > 1e-12) {
        *when = arrival;
        return true;
      }
    }
    return false;
  }
  bool atRest() {
    std::lock_guard<std::mutex> lock(mutex_);
    return velocity_[0] == 0.0 && velocity_[1] == 0.0;
  }
  void forget() {
    std::lock_guard<std::mutex> lock(mutex_);
    arrivals_.clear();
  }

 private:
  void onCommand(int wheel, double value) {
    const Clock::time_point now = Clock::now();
    std::lock_guard<std::mutex> lock(mutex_);
    integrate(now);
    velocity_[wheel] = value;
    arrivals_.emplace_back(now, value);
  }
  void integrate(Clock::time_point now) {
    const double dt = secondsBetween(last_, now);
    angle_[0] += velocity_[0] * dt;
    angle_[1] += velocity_[1] * dt;
    last_ = now;
  }
  void publishLoop() {
    auto next = Clock::now();
    while (running_ && ros::ok()) {
      sensor_msgs::JointState msg;
      msg.header.stamp = ros::Time::now();
      msg.name = {"left_wheel_joint", "right_wheel_joint"};
      {
        std::lock_guard<std::mutex> lock(mutex_);
        integrate(Clock::now());
        msg.position = {angle_[0], angle_[1]};
        msg.velocity = {velocity_[0], velocity_[1]};
      }
      states_pub_.publish(msg);
      next += std::chrono::milliseconds(2);
      std::this_thread::sleep_until(next);
    }
  }

  ros::NodeHandle nh_;
  ros::Subscriber left_sub_, right_sub_;
  ros::Publisher states_pub_;
  std::mutex mutex_;
  double velocity_[2] = {0.0, 0.0};
  double angle_[2] = {0.0, 0.0};
  Clock::time_point last_ = Clock::now();
  std::vector<std::pair<Clock::time_point, double>> arrivals_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

int fail(const std::string& what) {
  std::fprintf(stderr, "node_probe: %s\n", what.c_str());
  return 1;
}

// Each trial: the robot idle and at rest, wait a random fraction of a period (so that the
// commands arrive at every phase of the control loop), publish one short `and stop` command and
// time its STARTED reply and the first set-point that differs from 0.
int latency(const std::string& ns, int trials, double period) {
  Robot robot(ns);
  std::unique_ptr<LoopbackWheels> wheels;
  std::string driver;
  ros::param::get(ns + "/leg_node/driver", driver);
  const bool hardware = driver == "yamabico_leg/JointTopicDriver";
  if (hardware) wheels = std::make_unique<LoopbackWheels>(ns);
  if (!robot.waitConnected(30.0)) return fail("no leg_node in " + ns);
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (wheels && !wheels->connected() && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (wheels && !wheels->connected()) return fail("the JointTopicDriver does not publish");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));

  std::mt19937 random(20261214);
  std::uniform_real_distribution<double> phase(0.0, period);
  std::vector<double> started, setpoint;
  for (int trial = 0; trial < trials && ros::ok(); ++trial) {
    std::this_thread::sleep_for(std::chrono::duration<double>(0.02 + phase(random)));
    const std::size_t before = robot.replyCount();
    if (wheels) wheels->forget();
    // 0.1 m/s for 5 mm: a triangular profile of 0.2 s that ends at rest.
    const Clock::time_point sent = robot.send("gostraight in 0.1 until SSO = 0.005 and stop");
    uint32_t id = 0;
    const bool done = robot.waitFor(
        [&](const std::vector<TimedReply>& r) {
          for (std::size_t i = before; i < r.size(); ++i) {
            if (r[i].reply.kind == yamabico_leg::Reply::ACCEPTED) id = r[i].reply.command_id;
            if (id != 0 && r[i].reply.command_id == id && isFinal(r[i].reply.kind)) return true;
          }
          return false;
        },
        10.0);
    if (!done) return fail("no final reply in trial " + std::to_string(trial));
    for (const TimedReply& r : robot.replies()) {
      if (r.reply.command_id == id && r.reply.kind == yamabico_leg::Reply::STARTED) {
        started.push_back(secondsBetween(sent, r.arrival));
      }
    }
    if (wheels) {
      Clock::time_point first;
      if (!wheels->firstChange(sent, 0.0, &first)) {
        return fail("no changed set-point in trial " + std::to_string(trial));
      }
      setpoint.push_back(secondsBetween(sent, first));
      const auto rest_deadline = Clock::now() + std::chrono::seconds(5);
      while (!wheels->atRest() && Clock::now() < rest_deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      if (!wheels->atRest()) return fail("the set-points did not return to 0");
    }
  }
  std::printf(
      "{\"mode\":\"latency\",\"driver\":\"%s\",\"period\":%.9g,\"started\":%s,"
      "\"setpoint\":%s}\n",
      driver.c_str(), period, join(started).c_str(), join(setpoint).c_str());
  return 0;
}

// A queue of turns and spins (each with its transient) long enough to keep a robot moving for
// `seconds`: 0.4 m/s on radius +-0.5 m for a quarter turn takes about 2.2 s with its transient.
std::string movingSequence(double seconds) {
  std::string text;
  const int commands = static_cast<int>(std::ceil(seconds / 1.5)) + 4;
  for (int i = 0; i < commands; ++i) {
    switch (i % 4) {
      case 0:
        text += "turn with 0.5 in 0.4 until DDO = 1.5708;\n";
        break;
      case 1:
        text += "gostraight in 0.3 until SSO = 0.4;\n";
        break;
      case 2:
        text += "turn with -0.5 in 0.4 until DDO = -1.5708;\n";
        break;
      case 3:
        text += "spin in 0.5 until DDO = 0.5;\n";
        break;
    }
  }
  return text;
}

int drive(double seconds, int windows, const std::vector<std::string>& namespaces) {
  std::vector<std::unique_ptr<Robot>> robots;
  for (const std::string& ns : namespaces) robots.push_back(std::make_unique<Robot>(ns));
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (!robots[i]->waitConnected(60.0)) return fail("no leg_node in " + namespaces[i]);
  }
  ros::NodeHandle nh;
  std::atomic<uint64_t> transforms{0};
  ros::Subscriber tf_sub = nh.subscribe<tf2_msgs::TFMessage>(
      "/tf", 10000,
      [&](const tf2_msgs::TFMessage::ConstPtr& m) { transforms += m->transforms.size(); },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  for (auto& robot : robots) robot->send(movingSequence(windows * seconds + 5.0));
  std::this_thread::sleep_for(std::chrono::seconds(2));  // connections settled, all moving
  // Windows back to back; the caller measures the nodes' CPU over each (it reads the open and
  // closed lines as they come).
  for (int window = 0; window < windows; ++window) {
    for (auto& robot : robots) robot->loopStatistics();  // the window starts now
    std::vector<uint64_t> status0, odom0;
    for (auto& robot : robots) {
      status0.push_back(robot->statuses);
      odom0.push_back(robot->odometries);
    }
    const uint64_t tf0 = transforms;
    const Clock::time_point start = Clock::now();
    std::printf("{\"mode\":\"drive_window_open\"}\n");
    std::fflush(stdout);
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    const double elapsed = secondsBetween(start, Clock::now());
    std::vector<uint64_t> status1, odom1;
    for (auto& robot : robots) {
      status1.push_back(robot->statuses);
      odom1.push_back(robot->odometries);
    }
    const uint64_t tf1 = transforms;
    std::printf("{\"mode\":\"drive_window_closed\"}\n");
    std::fflush(stdout);
    std::string loops = "[";
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const std::string line = robots[i]->loopStatistics();
      if (line.empty()) return fail("no loop statistics from " + namespaces[i]);
      loops += (i ? ",\"" : "\"") + line + "\"";
    }
    loops += "]";
    std::vector<double> status_rate, odom_rate, finals;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      status_rate.push_back((status1[i] - status0[i]) / elapsed);
      odom_rate.push_back((odom1[i] - odom0[i]) / elapsed);
      double final_replies = 0;
      for (const TimedReply& r : robots[i]->replies()) final_replies += isFinal(r.reply.kind);
      finals.push_back(final_replies);
    }
    std::printf(
        "{\"mode\":\"drive\",\"seconds\":%.6f,\"status_rate\":%s,\"odom_rate\":%s,"
        "\"tf_rate\":%.6f,\"final_replies\":%s,\"loop_statistics\":%s}\n",
        elapsed, join(status_rate).c_str(), join(odom_rate).c_str(), (tf1 - tf0) / elapsed,
        join(finals).c_str(), loops.c_str());
    std::fflush(stdout);
  }
  return 0;
}

// One long queue on a node that drives /clock: simulated seconds between its first STARTED and
// its last TERMINATED reply (their stamps) over the wall seconds between their arrivals.
int realtime(const std::string& ns, double sim_seconds) {
  Robot robot(ns);
  if (!robot.waitConnected(30.0)) return fail("no leg_node in " + ns);
  std::string text;
  int commands = 0;
  // Each pair: 1 m straight at 0.5 m/s, then a half turn on radius 0.5 m: about 6.2 s of motion.
  for (double t = 0.0; t < sim_seconds; t += 6.2) {
    text += "gostraight in 0.5 until SSO = 1.0;\nturn with 0.5 in 0.5 until DDO = 3.14159;\n";
    commands += 2;
  }
  robot.send(text);
  const bool done = robot.waitFor(
      [&](const std::vector<TimedReply>& r) {
        int finals = 0;
        for (const TimedReply& x : r) finals += isFinal(x.reply.kind);
        return finals >= commands;
      },
      3600.0);
  if (!done) return fail("the queue did not finish");
  const std::vector<TimedReply> r = robot.replies();
  const auto first = std::find_if(r.begin(), r.end(), [](const TimedReply& x) {
    return x.reply.kind == yamabico_leg::Reply::STARTED;
  });
  const auto last =
      std::find_if(r.rbegin(), r.rend(), [](const TimedReply& x) { return isFinal(x.reply.kind); });
  int others = 0;  // CANCELLED, ABORTED, ERROR, ...
  for (const TimedReply& x : r)
    others += x.reply.kind != yamabico_leg::Reply::ACCEPTED &&
              x.reply.kind != yamabico_leg::Reply::STARTED &&
              x.reply.kind != yamabico_leg::Reply::TERMINATED;
  const double sim = (last->reply.header.stamp - first->reply.header.stamp).toSec();
  const double wall = secondsBetween(first->arrival, last->arrival);
  std::printf(
      "{\"mode\":\"realtime\",\"commands\":%d,\"sim_seconds\":%.6f,\"wall_seconds\":%.6f,"
      "\"other_replies\":%d}\n",
      commands, sim, wall, others);
  return 0;
}

// Loads (or unloads) one nodelet per namespace, named NS/leg_node so that its private namespace
// (parameters, ~loop_statistics) is leg_node's. One at a time: the manager loads one at a time.
int nodelets(bool load, const std::string& manager, const std::string& type,
             const std::vector<std::string>& namespaces) {
  const std::string service = manager + (load ? "/load_nodelet" : "/unload_nodelet");
  // Polled rather than waitForService(), which logs to stdout (the JSON's channel).
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (!ros::service::exists(service, false) && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (!ros::service::exists(service, false)) return fail("no " + service);
  std::vector<double> seconds;
  for (const std::string& ns : namespaces) {
    const std::string name = (ns == "/" ? "" : ns) + "/leg_node";
    const Clock::time_point start = Clock::now();
    bool ok = false;
    if (load) {
      nodelet::NodeletLoad call;
      call.request.name = name;
      call.request.type = type;
      ok = ros::service::call(service, call) && call.response.success;
    } else {
      nodelet::NodeletUnload call;
      call.request.name = name;
      ok = ros::service::call(service, call) && call.response.success;
    }
    if (!ok) return fail(service + " " + name + " failed (see the manager's log)");
    seconds.push_back(secondsBetween(start, Clock::now()));
  }
  std::printf("{\"mode\":\"%s\",\"seconds\":%s}\n", load ? "load" : "unload",
              join(seconds).c_str());
  return 0;
}

// The floor of any periodic loop: a thread that wakes at RATE Hz and does nothing.
int baseline(double rate, double seconds) {
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate));
  timespec cpu0{}, cpu1{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu0);
  const Clock::time_point start = Clock::now();
  Clock::time_point next = start;
  const long wakes = std::lround(rate * seconds);
  for (long i = 0; i < wakes; ++i) {
    next += period;
    std::this_thread::sleep_until(next);
  }
  const double wall = secondsBetween(start, Clock::now());
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu1);
  const double cpu = (cpu1.tv_sec - cpu0.tv_sec) + 1e-9 * (cpu1.tv_nsec - cpu0.tv_nsec);
  std::printf("{\"mode\":\"baseline\",\"rate\":%.6g,\"wall_seconds\":%.6f,\"cpu_seconds\":%.6f}\n",
              rate, wall, cpu);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "baseline") {  // no ROS at all
    return baseline(std::stod(argv[2]), std::stod(argv[3]));
  }
  ros::init(argc, argv, "node_probe", ros::init_options::AnonymousName);
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) return fail("usage: node_probe latency|drive|realtime ...");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const std::string mode = args[0];
  int rc = 1;
  if (mode == "latency" && args.size() == 4) {
    rc = latency(args[1], std::stoi(args[2]), std::stod(args[3]));
  } else if (mode == "drive" && args.size() >= 4) {
    rc = drive(std::stod(args[1]), std::stoi(args[2]),
               std::vector<std::string>(args.begin() + 3, args.end()));
  } else if (mode == "load" && args.size() >= 4) {
    rc = nodelets(true, args[1], args[2], std::vector<std::string>(args.begin() + 3, args.end()));
  } else if (mode == "unload" && args.size() >= 3) {
    rc = nodelets(false, args[1], "", std::vector<std::string>(args.begin() + 2, args.end()));
  } else if (mode == "realtime" && args.size() == 3) {
    rc = realtime(args[1], std::stod(args[2]));
  } else {
    rc = fail("bad arguments; usage in bench/node_probe.cpp");
  }
  spinner.stop();
  ros::shutdown();
  return rc;
}
