#include "call_lanes.h"

#include <algorithm>
#include <deque>
#include <thread>
#include <utility>

#include "thread_annotations.h"

namespace yamabico_leg {
namespace panel {

struct CallLanes::Lane {
  struct Job {
    std::string label;
    std::function<void()> run;
  };
  explicit Lane(uint64_t lane_id) : id(lane_id) {}

  void retire() EXCLUDES(mutex) {
    MutexLock lock(mutex);
    stop = true;
    jobs.clear();
    changed.notify_all();
  }
  bool done() EXCLUDES(mutex) {
    MutexLock lock(mutex);
    return finished;
  }

  const uint64_t id;
  Mutex mutex;
  ConditionVariable changed;
  std::deque<Job> jobs GUARDED_BY(mutex);
  bool stop GUARDED_BY(mutex) = false;
  bool finished GUARDED_BY(mutex) = false;  // the thread is done
  bool running GUARDED_BY(mutex) = false;
  std::string running_label GUARDED_BY(mutex);
  std::chrono::steady_clock::time_point running_since GUARDED_BY(mutex);
};

std::shared_ptr<CallLanes::Lane> CallLanes::start(uint64_t id) {
  auto lane = std::make_shared<Lane>(id);
  // Detached: a call hung on a stuck node must not hold up rviz's exit (the destructor).
  std::thread([lane] { run(lane); }).detach();
  return lane;
}

void CallLanes::run(const std::shared_ptr<Lane>& lane) {
  MutexLock lock(lane->mutex);
  for (;;) {
    lane->changed.wait(
        lock, [&]() NO_THREAD_SAFETY_ANALYSIS { return lane->stop || !lane->jobs.empty(); });
    if (lane->stop) break;
    Lane::Job job = std::move(lane->jobs.front());
    lane->jobs.pop_front();
    lane->running = true;
    lane->running_label = job.label;
    lane->running_since = std::chrono::steady_clock::now();
    lock.unlock();
    job.run();
    job.run = nullptr;  // what it holds is released here, on the lane's thread
    lock.lock();
    lane->running = false;
  }
  lane->finished = true;
  lane->changed.notify_all();
}

CallLanes::~CallLanes() {
  if (current_) retired_.push_back(std::move(current_));
  for (const auto& lane : retired_) lane->retire();
  const auto deadline = std::chrono::steady_clock::now() + kExitWait;
  for (const auto& lane : retired_) {
    MutexLock lock(lane->mutex);
    const auto left = std::max(deadline - std::chrono::steady_clock::now(),
                               std::chrono::steady_clock::duration::zero());
    lane->changed.wait_for(lock, left, [&]() NO_THREAD_SAFETY_ANALYSIS { return lane->finished; });
  }
}

void CallLanes::post(uint64_t lane, std::string label, std::function<void()> job) {
  retired_.erase(std::remove_if(retired_.begin(), retired_.end(),
                                [](const std::shared_ptr<Lane>& l) { return l->done(); }),
                 retired_.end());
  if (current_ && current_->id != lane) {
    current_->retire();
    retired_.push_back(std::move(current_));
  }
  if (!current_) current_ = start(lane);
  MutexLock lock(current_->mutex);
  current_->jobs.push_back(Lane::Job{std::move(label), std::move(job)});
  current_->changed.notify_all();
}

std::optional<RunningCall> CallLanes::running() const {
  if (!current_) return std::nullopt;
  MutexLock lock(current_->mutex);
  if (!current_->running) return std::nullopt;
  return RunningCall{
      current_->running_label,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - current_->running_since)
          .count()};
}

}  // namespace panel
}  // namespace yamabico_leg
