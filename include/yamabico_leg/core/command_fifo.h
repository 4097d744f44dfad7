// The FIFO storage of motion commands (paper 2.2): the first one executes; the others wait.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

#include "yamabico_leg/core/motion_command.h"

namespace yamabico_leg {
namespace core {

struct QueuedCommand {
  uint32_t id = 0;
  MotionCommand command;
};

// Waiting commands only; the executing one is held by the engine. `capacity` counts both.
class CommandFifo {
 public:
  explicit CommandFifo(std::size_t capacity) : capacity_(capacity) {}

  std::size_t capacity() const { return capacity_; }
  std::size_t waiting() const { return queue_.size(); }
  bool empty() const { return queue_.empty(); }
  // How many more commands fit, given whether one is executing.
  std::size_t room(bool executing) const {
    const std::size_t used = queue_.size() + (executing ? 1 : 0);
    return used >= capacity_ ? 0 : capacity_ - used;
  }
  void push(QueuedCommand command) { queue_.push_back(std::move(command)); }
  QueuedCommand pop() {
    QueuedCommand front = std::move(queue_.front());
    queue_.pop_front();
    return front;
  }
  // Removes and returns the waiting commands with id < `before_id`, in order (cancel).
  std::deque<QueuedCommand> removeBefore(uint32_t before_id) {
    std::deque<QueuedCommand> removed;
    while (!queue_.empty() && queue_.front().id < before_id) removed.push_back(pop());
    return removed;
  }
  // Removes and returns the waiting commands whose id is in `ids`, in queue order; the others
  // keep their order (LegEngine::cancelCommands).
  template <typename Ids>
  std::deque<QueuedCommand> removeIds(const Ids& ids) {
    std::deque<QueuedCommand> removed, kept;
    for (QueuedCommand& q : queue_) {
      (ids.count(q.id) != 0 ? removed : kept).push_back(std::move(q));
    }
    queue_.swap(kept);
    return removed;
  }
  const std::deque<QueuedCommand>& commands() const { return queue_; }

 private:
  std::size_t capacity_;
  std::deque<QueuedCommand> queue_;
};

}  // namespace core
}  // namespace yamabico_leg
