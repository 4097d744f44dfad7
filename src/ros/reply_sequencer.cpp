#include "reply_sequencer.h"

namespace yamabico_leg {

void ReplySequencer::setNewest(uint64_t newest) {
  next_ = newest + 1;
  pending_.erase(pending_.begin(), pending_.lower_bound(next_));
}

void ReplySequencer::add(const Reply& reply) {
  if (reply.seq >= next_) pending_.emplace(reply.seq, reply);  // a second copy is kept once
}

std::optional<ReplySequencer::Lost> ReplySequencer::merge(const GetReplies::Response& response) {
  std::optional<Lost> lost;
  if (response.oldest > next_ && !response.replies.empty()) {
    lost = Lost{next_, response.oldest - 1};
    next_ = response.oldest;
    pending_.erase(pending_.begin(), pending_.lower_bound(next_));
  }
  for (const auto& r : response.replies) add(r);
  return lost;
}

std::optional<ReplySequencer::Lost> ReplySequencer::skipGap() {
  if (!hasGap()) return std::nullopt;
  const Lost lost{next_, pending_.begin()->first - 1};
  next_ = pending_.begin()->first;
  return lost;
}

std::vector<Reply> ReplySequencer::takeReady() {
  std::vector<Reply> ready;
  while (!pending_.empty() && pending_.begin()->first == next_) {
    ready.push_back(std::move(pending_.begin()->second));
    pending_.erase(pending_.begin());
    ++next_;
  }
  return ready;
}

}  // namespace yamabico_leg
