// RequestQueue: jobs handed from any thread (the ROS callbacks) to the one thread that runs them
// (the control thread, between ticks). A mutex-guarded queue whose condition variable wakes the
// waiting thread at once, so a request does not wait for the next control period. (Not a
// ros::CallbackQueue: that one makes a futex call on every wait even when nothing was posted, a
// cost at every tick; bench/results.md, item 8.)
//
// Classes: RequestQueue. Threads: post() and call() from any thread except the consumer;
// runAvailable() on the consumer thread only.
#pragma once

#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "thread_annotations.h"

namespace yamabico_leg {

class RequestQueue {
 public:
  using Job = std::function<void()>;

  // Queues `job`; it runs on the consumer thread at its next runAvailable().
  void post(Job job) EXCLUDES(mutex_);
  // Queues `job` and waits until it has run, up to `timeout` wall seconds. False and `error`
  // when the consumer did not take it in time: the job then never runs.
  bool call(Job job, double timeout, std::string* error);
  // Consumer thread: runs the jobs that are queued, waiting up to `timeout` wall seconds for
  // the first one (0: does not wait). Jobs posted while these run wait for the next call.
  void runAvailable(double timeout) EXCLUDES(mutex_);

 private:
  Mutex mutex_;
  ConditionVariable posted_;
  std::vector<Job> jobs_ GUARDED_BY(mutex_);
};

}  // namespace yamabico_leg
