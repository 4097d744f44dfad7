#include "request_queue.h"

#include <atomic>
#include <chrono>
#include <future>
#include <memory>

namespace yamabico_leg {
void RequestQueue::post(Job job) {
  {
    MutexLock lock(mutex_);
    jobs_.push_back(std::move(job));
  }
  posted_.notify_one();
}

bool RequestQueue::call(Job job, double timeout, std::string* error) {
  // 0: waiting, 1: taken by the consumer, 2: given up by the caller (the consumer then skips it).
  struct Pending {
    std::atomic<int> phase{0};
    std::promise<void> done;
  };
  auto pending = std::make_shared<Pending>();
  std::future<void> done = pending->done.get_future();
  post([pending, job = std::move(job)] {
    int waiting = 0;
    if (!pending->phase.compare_exchange_strong(waiting, 1)) return;
    job();
    pending->done.set_value();
  });
  if (done.wait_for(std::chrono::duration<double>(timeout)) == std::future_status::ready) {
    return true;
  }
  int waiting = 0;
  if (pending->phase.compare_exchange_strong(waiting, 2)) {
    *error = "the control loop did not take the request within " + std::to_string(timeout) +
             " s; nothing was done";
    return false;
  }
  done.wait();  // taken just now: it finishes quickly
  return true;
}

void RequestQueue::runAvailable(double timeout) {
  std::vector<Job> jobs;
  {
    MutexLock lock(mutex_);
    if (jobs_.empty() && timeout > 0.0) {
      posted_.wait_for(lock, std::chrono::duration<double>(timeout),
                       [this]() NO_THREAD_SAFETY_ANALYSIS { return !jobs_.empty(); });
    }
    jobs.swap(jobs_);
  }
  for (Job& job : jobs) job();
}

}  // namespace yamabico_leg
