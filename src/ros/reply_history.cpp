#include "reply_history.h"

#include <algorithm>

#include <ros/serialization.h>

namespace yamabico_leg {

ReplyHistory::ReplyHistory(std::size_t max_replies, std::size_t max_bytes)
    : max_replies_(std::max<std::size_t>(1, max_replies)), max_bytes_(max_bytes) {}

std::size_t ReplyHistory::replyBytes(const Reply& reply) {
  return ros::serialization::serializationLength(reply);
}

void ReplyHistory::add(const Reply& reply) {
  const std::size_t size = replyBytes(reply);
  auto kept = std::make_shared<const Reply>(reply);
  MutexLock lock(mutex_);
  entries_.push_back(Entry{std::move(kept), size});
  bytes_ += size;
  newest_ = reply.seq;
  while (entries_.size() > 1 && (entries_.size() > max_replies_ || bytes_ > max_bytes_)) {
    bytes_ -= entries_.front().bytes;
    entries_.pop_front();
  }
}

ReplyHistory::Since ReplyHistory::since(uint64_t seq) const {
  Since result;
  std::vector<std::shared_ptr<const Reply>> wanted;
  {
    MutexLock lock(mutex_);
    result.newest = newest_;
    if (entries_.empty()) {
      result.oldest = newest_ + 1;
      return result;
    }
    const uint64_t oldest = entries_.front().reply->seq;
    result.oldest = oldest;
    if (seq >= newest_) return result;
    // Seqs are contiguous: the first one wanted is at index (seq + 1 - oldest), or 0.
    const std::size_t first = seq < oldest ? 0 : static_cast<std::size_t>(seq + 1 - oldest);
    wanted.reserve(entries_.size() - first);
    for (std::size_t i = first; i < entries_.size(); ++i) wanted.push_back(entries_[i].reply);
  }
  result.replies.reserve(wanted.size());
  for (const auto& reply : wanted) result.replies.push_back(*reply);
  return result;
}

uint64_t ReplyHistory::newest() const {
  MutexLock lock(mutex_);
  return newest_;
}

std::size_t ReplyHistory::size() const {
  MutexLock lock(mutex_);
  return entries_.size();
}

std::size_t ReplyHistory::bytes() const {
  MutexLock lock(mutex_);
  return bytes_;
}

}  // namespace yamabico_leg
