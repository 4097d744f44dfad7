// RequestQueue: jobs handed from any thread (the ROS callbacks) to the one thread that runs them
// (the control thread, between ticks). A mutex-guarded ros::CallbackQueue, which wakes the
// waiting thread at once, so a request does not wait for the next control period.
//
// Classes: RequestQueue. Threads: post() and call() from any thread except the consumer;
// runAvailable() on the consumer thread only.
#pragma once

#include <functional>
#include <string>

#include <ros/callback_queue.h>

namespace yamabico_leg {

class RequestQueue {
 public:
  using Job = std::function<void()>;

  // Queues `job`; it runs on the consumer thread at its next runAvailable().
  void post(Job job);

  // Queues `job` and waits until it has run, up to `timeout` wall seconds. False and `error`
  // when the consumer did not take it in time: the job then never runs.
  bool call(Job job, double timeout, std::string* error);

  // Consumer thread: runs the jobs that are queued, waiting up to `timeout` wall seconds for
  // the first one (0: does not wait).
  void runAvailable(double timeout);

 private:
  ros::CallbackQueue queue_;
};

}  // namespace yamabico_leg
