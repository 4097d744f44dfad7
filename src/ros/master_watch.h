// MasterWatch: registers this node's topics and services again when the ROS master restarts
// (doc/contract.md 8 "Master restart"). roscpp registers with the master only when a topic or a
// service is created, so a master killed and started again on the same URI knows nothing of the
// node: new clients never find it. Existing connections are peer to peer and keep working.
//
// Its own thread polls the master's pid every `period` (getPid, no waiting for an absent master:
// a refused connection returns at once). When the pid changes, or the master answers after being
// unreachable, it registers every publisher, subscriber and service of the node again with the
// master's XML-RPC API and logs INFO "ROS master restarted (pid A -> B): re-registered N topics
// and M services". Subscribers also get the publishers the master returns (as roscpp does when it
// subscribes). Parameters are not set again: the node reads them at start only.
//
// Classes: MasterWatch. Threads: its own "master_watch" thread; start()/stop() from the main
// thread.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <ros/duration.h>

namespace yamabico_leg {

class MasterWatch {
 public:
  explicit MasterWatch(ros::WallDuration period = ros::WallDuration(1.0));
  ~MasterWatch();
  MasterWatch(const MasterWatch&) = delete;
  MasterWatch& operator=(const MasterWatch&) = delete;

  // Starts the thread; call once the node's topics and services are advertised.
  void start();
  void stop();

  // The process's one started MasterWatch, shared by every LegNode in it (several LegNodelets in
  // one manager: the watch re-registers everything the process has, so one is enough); it stops
  // when the last holder lets it go. Any thread. The first call makes and starts it with `period`
  // (later calls share it, whatever period they ask); a zero period: no watch (nullptr), unless
  // one runs already.
  static std::shared_ptr<MasterWatch> shared(ros::WallDuration period = ros::WallDuration(1.0));

 private:
  void run();
  // One poll: the master's pid, or -1 when it cannot be reached.
  static int masterPid();
  // The services of this node the master lists (kept from the last poll of a live master: after a
  // restart the master has forgotten them, and roscpp offers no list of its own).
  std::vector<std::string> servicesAtMaster() const;
  // Registers everything again; returns (topics, services) registered.
  std::pair<int, int> registerAgain(const std::vector<std::string>& services) const;

  const ros::WallDuration period_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
};

}  // namespace yamabico_leg
