// A stand-in for leg_node's leg/sequence action (doc/contract.md 7.4) for the planner's rostests,
// built on leg/execute and leg/reply only: a goal's text is executed, its replies are its
// feedback, and it ends when every one of its commands has a final reply (SUCCEEDED when all
// TERMINATED, else ABORTED; REJECTED on a text error). A cancel terminates the executing command
// (leg/terminate) and cancels the waiting ones (leg/cancel): enough for one client at a time.
// When leg/sequence is already served (leg_node has its own), it logs so and exits: the tests
// then run against the real server.
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <actionlib/server/action_server.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include "message_conversions.h"
#include "yamabico_leg/Execute.h"
#include "yamabico_leg/ExecuteSequenceAction.h"
#include "yamabico_leg/Reply.h"

namespace yamabico_leg {
namespace {

using Server = actionlib::ActionServer<ExecuteSequenceAction>;
using Handle = Server::GoalHandle;

class FakeSequenceServer {
 public:
  explicit FakeSequenceServer(ros::NodeHandle& nh) : nh_(nh) {
    execute_ = nh_.serviceClient<Execute>("leg/execute");
    terminate_ = nh_.serviceClient<std_srvs::Trigger>("leg/terminate");
    cancel_ = nh_.serviceClient<std_srvs::Trigger>("leg/cancel");
    replies_ = nh_.subscribe("leg/reply", 100000, &FakeSequenceServer::onReply, this,
                             ros::TransportHints().tcpNoDelay());
  }

  bool waitForLeg() {
    if (!execute_.waitForExistence(ros::Duration(-1))) return false;
    while (ros::ok() && replies_.getNumPublishers() == 0) ros::WallDuration(0.01).sleep();
    return ros::ok();
  }

  void start() {
    server_ = std::make_unique<Server>(
        nh_, "leg/sequence", [this](Handle h) { onGoal(h); }, [this](Handle h) { onCancel(h); },
        false);
    server_->start();
  }

 private:
  struct Goal {
    Handle handle;
    std::vector<uint32_t> ids;
    bool cancelled = false;
  };

  void onGoal(Handle handle) {
    if (handle.getGoal()->text.empty()) {
      handle.setRejected(ExecuteSequenceResult(), "fake_sequence_server: text goals only");
      return;
    }
    Execute srv;
    srv.request.text = handle.getGoal()->text;
    if (!execute_.call(srv) || !srv.response.success) {
      ExecuteSequenceResult result;
      result.message = srv.response.message;
      handle.setRejected(result, srv.response.message);
      return;
    }
    handle.setAccepted();
    std::lock_guard<std::mutex> lock(mutex_);
    goals_[handle.getGoalID().id] = Goal{handle, srv.response.ids, false};
    finishLocked();
  }

  void onCancel(Handle handle) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = goals_.find(handle.getGoalID().id);
      if (it == goals_.end()) return;
      it->second.cancelled = true;
    }
    std_srvs::Trigger trigger;
    cancel_.call(trigger);     // the waiting ones first, so terminate does not start the next
    terminate_.call(trigger);  // the executing one
  }

  void onReply(const Reply::ConstPtr& reply) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (isFinalReply(reply->kind)) finals_[reply->command_id] = *reply;
    for (auto& [id, goal] : goals_) {
      for (uint32_t command : goal.ids) {
        if (command == reply->command_id) {
          ExecuteSequenceFeedback feedback;
          feedback.reply = *reply;
          goal.handle.publishFeedback(feedback);
        }
      }
    }
    finishLocked();
  }

  void finishLocked() {
    for (auto it = goals_.begin(); it != goals_.end();) {
      Goal& goal = it->second;
      ExecuteSequenceResult result;
      bool all = true, terminated = true;
      for (uint32_t command : goal.ids) {
        auto f = finals_.find(command);
        if (f == finals_.end()) {
          all = false;
          break;
        }
        result.finals.push_back(f->second);
        terminated = terminated && f->second.kind == Reply::TERMINATED;
      }
      if (!all) {
        ++it;
        continue;
      }
      if (goal.cancelled) {
        result.message = "cancelled";
        goal.handle.setCanceled(result, result.message);
      } else if (terminated) {
        result.success = true;
        result.message = "every command TERMINATED";
        goal.handle.setSucceeded(result, result.message);
      } else {
        result.message = "a command was not TERMINATED";
        goal.handle.setAborted(result, result.message);
      }
      it = goals_.erase(it);
    }
  }

  ros::NodeHandle nh_;
  ros::ServiceClient execute_, terminate_, cancel_;
  ros::Subscriber replies_;
  std::unique_ptr<Server> server_;
  std::mutex mutex_;
  std::map<std::string, Goal> goals_;
  std::map<uint32_t, Reply> finals_;
};

// leg/sequence is served by someone else (leg_node).
bool sequenceServed(const ros::NodeHandle& nh) {
  const std::string status = nh.resolveName("leg/sequence/status");
  ros::master::V_TopicInfo topics;
  if (!ros::master::getTopics(topics)) return false;
  for (const auto& t : topics) {
    if (t.name == status) return true;
  }
  return false;
}

}  // namespace
}  // namespace yamabico_leg

int main(int argc, char** argv) {
  ros::init(argc, argv, "fake_sequence_server");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  yamabico_leg::FakeSequenceServer server(nh);
  if (!server.waitForLeg()) return 0;
  ros::WallDuration(1.0).sleep();  // leg_node advertises its action before or with its services
  if (yamabico_leg::sequenceServed(nh)) {
    ROS_INFO("fake_sequence_server: leg/sequence is already served (leg_node): not needed");
    ros::waitForShutdown();  // stays up, idle: rostest treats an exiting node as a failure
    return 0;
  }
  ROS_WARN("fake_sequence_server: serving leg/sequence on leg/execute + leg/reply (tests only)");
  server.start();
  ros::waitForShutdown();
  return 0;
}
