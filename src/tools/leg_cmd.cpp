// leg_cmd "<sequence>": sends a command sequence (README, "The command language") through
// leg/execute, prints every reply on leg/reply as it comes, and waits for the final reply
// (TERMINATED, CANCELLED or ABORTED) of every motion command it queued. Exit 0 when they all came;
// 1 on a rejected text (the error is printed) or when the leg cannot be reached; 2 on bad usage.
//
//   rosrun yamabico_leg leg_cmd "gostraight in 0.2 until SSO = 1; gostraight in 0 until speed = 0"
//   rosrun yamabico_leg leg_cmd --file plan.txt
//   rosrun yamabico_leg leg_cmd --timeout 60 "spin in 0.1 until DDO = 90deg"
#include <cinttypes>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <ros/ros.h>

#include "message_conversions.h"
#include "yamabico_leg/Execute.h"
#include "yamabico_leg/Reply.h"

namespace {

void print(const yamabico_leg::Reply& r) {
  std::printf("%.6f %-10s id=%" PRIu32, r.header.stamp.toSec(), yamabico_leg::replyKindName(r.kind),
              r.command_id);
  if (!r.tag.empty()) std::printf(" tag=%s", r.tag.c_str());
  if (!r.variable.empty()) std::printf(" %s=%.9g", r.variable.c_str(), r.value);
  if (!r.detail.empty()) std::printf(" (%s)", r.detail.c_str());
  const auto& s = r.status;
  std::printf(
      " | XX=%.6f YY=%.6f DD=%.6f SS=%.6f XXO=%.6f YYO=%.6f DDO=%.6f SSO=%.6f VR=%.6f "
      "VL=%.6f STR=%d CNS=%d\n",
      s.xx, s.yy, s.dd, s.ss, s.xxo, s.yyo, s.ddo, s.sso, s.vr, s.vl, s.str, s.cns);
  std::fflush(stdout);
}

class Client {
 public:
  void reply(const yamabico_leg::Reply::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (printing_) {
      print(*msg);
    } else {
      early_.push_back(*msg);  // before the execute response: printed once we know our ids
    }
    if (yamabico_leg::isFinalReply(msg->kind)) finished_.insert(msg->command_id);
    changed_.notify_all();
  }

  // From now on print replies as they come; print the ones that came earlier.
  void startPrinting() {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& r : early_) print(r);
    early_.clear();
    printing_ = true;
  }

  bool waitFor(const std::vector<uint32_t>& ids, double timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
    for (;;) {
      bool all = true;
      for (uint32_t id : ids) all = all && finished_.count(id);
      if (all) return true;
      if (!ros::ok() || (timeout > 0.0 && ros::WallTime::now() > deadline)) return false;
      changed_.wait_for(lock, std::chrono::milliseconds(50));
    }
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  bool printing_ = false;
  std::vector<yamabico_leg::Reply> early_;
  std::set<uint32_t> finished_;
};

int usage() {
  std::fprintf(stderr,
               "usage: leg_cmd [--timeout SECONDS] (\"<command sequence>\" | --file FILE)\n"
               "  sends the sequence through leg/execute and prints the replies until every\n"
               "  queued motion command has its final reply (timeout 0: wait forever)\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "leg_cmd", ros::init_options::AnonymousName);
  std::vector<std::string> args(argv + 1, argv + argc);
  std::string text;
  bool have_text = false;
  double timeout = 0.0;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--timeout" && i + 1 < args.size()) {
      timeout = std::atof(args[++i].c_str());
    } else if (args[i] == "--file" && i + 1 < args.size()) {
      std::ifstream in(args[++i]);
      if (!in) {
        std::fprintf(stderr, "leg_cmd: cannot read %s\n", args[i].c_str());
        return 2;
      }
      std::stringstream buffer;
      buffer << in.rdbuf();
      text = buffer.str();
      have_text = true;
    } else if (args[i] == "-h" || args[i] == "--help") {
      return usage();
    } else if (!have_text) {
      text = args[i];
      have_text = true;
    } else {
      return usage();
    }
  }
  if (!have_text) return usage();

  ros::NodeHandle nh;
  Client client;
  ros::Subscriber sub = nh.subscribe("leg/reply", 100000, &Client::reply, &client,
                                     ros::TransportHints().tcpNoDelay());
  ros::AsyncSpinner spinner(1);
  spinner.start();

  ros::ServiceClient execute = nh.serviceClient<yamabico_leg::Execute>("leg/execute");
  if (!execute.waitForExistence(ros::Duration(10.0))) {
    std::fprintf(stderr, "leg_cmd: service %s not available (is leg_node running?)\n",
                 execute.getService().c_str());
    return 1;
  }
  // Be connected to leg/reply before the leg makes the first reply.
  const ros::WallTime connect_deadline = ros::WallTime::now() + ros::WallDuration(5.0);
  while (sub.getNumPublishers() == 0 && ros::WallTime::now() < connect_deadline && ros::ok()) {
    ros::WallDuration(0.01).sleep();
  }
  if (sub.getNumPublishers() == 0) {
    std::fprintf(stderr, "leg_cmd: warning: not connected to %s; replies may be missed\n",
                 sub.getTopic().c_str());
  }

  yamabico_leg::Execute srv;
  srv.request.text = text;
  if (!execute.call(srv)) {
    std::fprintf(stderr, "leg_cmd: the call of %s failed\n", execute.getService().c_str());
    return 1;
  }
  if (!srv.response.success) {
    std::fprintf(stderr, "leg_cmd: rejected: %s\n", srv.response.message.c_str());
    return 1;
  }
  std::printf("accepted: %zu motion command(s)", srv.response.ids.size());
  for (uint32_t id : srv.response.ids) std::printf(" %" PRIu32, id);
  if (!srv.response.values.empty()) {
    std::printf("; values:");
    for (double v : srv.response.values) std::printf(" %.9g", v);
  }
  std::printf("\n");
  std::fflush(stdout);
  client.startPrinting();
  if (!client.waitFor(srv.response.ids, timeout)) {
    std::fprintf(stderr, "leg_cmd: %s before every command had its final reply\n",
                 ros::ok() ? "timed out" : "interrupted");
    return 1;
  }
  return 0;
}
