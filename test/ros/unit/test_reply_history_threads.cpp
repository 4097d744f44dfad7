// ReplyHistory from the threads leg_node uses it on, for ThreadSanitizer (scripts/tsan builds and
// runs this file with -fsanitize=thread; it also runs in the normal suite): add() on the control
// thread while leg/replies' since() runs on the two spinner threads, evicting by count and by
// bytes all the while. since() copies the replies outside the lock, from shared pointers that an
// add() may be evicting at that moment. Each check is what a client relies on (doc/contract.md
// 7.7): every reply seen once, in order, whole, or reported evicted; none lost unseen.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "reply_history.h"

namespace yamabico_leg {
namespace {

constexpr uint64_t kReplies = 20000;
constexpr std::size_t kKept = 256;
constexpr int kSpinners = 2;           // leg_node's AsyncSpinner threads
constexpr int kClientsPerSpinner = 2;  // clients whose leg/replies calls a spinner serves

// A detail whose length changes every 100 seqs (0 to 96 characters): where the kept details run
// long the byte bound evicts, where they run short the count bound.
std::size_t detailLength(uint64_t seq) { return (seq / 100) % 97; }
std::string detailOf(uint64_t seq) {
  return std::string(detailLength(seq), static_cast<char>('a' + seq % 26));
}

Reply makeReply(uint64_t seq) {
  Reply reply;
  reply.seq = seq;
  reply.kind = Reply::TERMINATED;
  reply.command_id = static_cast<uint32_t>(seq);
  reply.tag = "t" + std::to_string(seq);
  reply.detail = detailOf(seq);
  reply.value = static_cast<double>(seq);
  return reply;
}

// The reply a client got is the one added with that seq, every field of it.
bool whole(const Reply& reply) {
  return reply.command_id == static_cast<uint32_t>(reply.seq) &&
         reply.tag == "t" + std::to_string(reply.seq) && reply.detail == detailOf(reply.seq) &&
         reply.value == static_cast<double>(reply.seq) && reply.kind == Reply::TERMINATED;
}

// The byte budget: kKept replies of a middling detail (seq 4800: 48 characters). Every reply alone
// fits in it.
std::size_t byteBudget() { return kKept * ReplyHistory::replyBytes(makeReply(4800)); }

// The control thread: seq 1, 2, ... kReplies in publish order.
void addAll(ReplyHistory& history) {
  for (uint64_t seq = 1; seq <= kReplies; ++seq) {
    history.add(makeReply(seq));
    if (seq % 64 == 0) std::this_thread::yield();
  }
}

struct Client {
  uint64_t last_seen = 0;
  uint64_t received = 0;
  uint64_t evicted = 0;  // seqs the history said were gone before this client asked
  uint64_t oldest = 1;   // the last answer's oldest and newest: never go back
  uint64_t newest = 0;
  int bad = 0;
};

// One leg/replies call of a client that fills its gap from last_seen.
void ask(const ReplyHistory& history, Client* client) {
  const ReplyHistory::Since since = history.since(client->last_seen);
  if (since.oldest < client->oldest || since.newest < client->newest) ++client->bad;
  if (since.oldest > since.newest + 1 || since.replies.size() > kKept) ++client->bad;
  client->oldest = since.oldest;
  client->newest = since.newest;
  const uint64_t first = std::max(client->last_seen + 1, since.oldest);
  if (since.replies.empty()) {
    if (since.newest > client->last_seen && since.newest >= since.oldest) ++client->bad;
    return;
  }
  client->evicted += first - (client->last_seen + 1);
  uint64_t expected = first;
  for (const Reply& reply : since.replies) {
    if (reply.seq != expected++ || !whole(reply)) ++client->bad;
  }
  if (since.replies.back().seq != since.newest) ++client->bad;  // up to the newest added
  client->received += since.replies.size();
  client->last_seen = since.replies.back().seq;
}

// Each spinner thread serves the calls of its clients in turn until they have seen the last reply.
TEST(ReplyHistoryThreads, ClientsFillingTheirGapsSeeEveryReplyOnceOrEvicted) {
  ReplyHistory history(kKept, byteBudget());
  std::vector<Client> clients(kSpinners * kClientsPerSpinner);
  std::vector<std::thread> spinners;
  for (int s = 0; s < kSpinners; ++s) {
    spinners.emplace_back([&, s] {
      Client* mine = &clients[s * kClientsPerSpinner];
      for (bool more = true; more;) {
        more = false;
        for (int c = 0; c < kClientsPerSpinner; ++c) {
          ask(history, &mine[c]);
          more = more || mine[c].last_seen < kReplies;
        }
      }
    });
  }
  std::thread control([&history] { addAll(history); });
  control.join();
  for (std::thread& t : spinners) t.join();
  for (const Client& client : clients) {
    EXPECT_EQ(client.bad, 0);
    EXPECT_EQ(client.last_seen, kReplies);
    EXPECT_EQ(client.received + client.evicted, kReplies);  // each seq once: seen or evicted
  }
  EXPECT_EQ(history.newest(), kReplies);
  EXPECT_LE(history.size(), kKept);
}

// A client that asks for everything kept (since 0) while add() evicts: one instant's replies,
// contiguous, within both bounds; newest() / size() / bytes() from another thread stay in bounds.
TEST(ReplyHistoryThreads, EverythingKeptIsOneInstantWithinBothBounds) {
  const std::size_t budget = byteBudget();
  ReplyHistory history(kKept, budget);
  std::atomic<bool> done{false};
  std::atomic<int> bad{0};
  std::atomic<int> bounded_by_bytes{0};  // answers of a full history below kKept replies
  std::atomic<int> bounded_by_count{0};  // answers of kKept replies
  std::vector<std::thread> spinners;
  for (int s = 0; s < kSpinners; ++s) {
    spinners.emplace_back([&] {
      while (!done.load()) {
        const ReplyHistory::Since since = history.since(0);
        std::size_t bytes = 0;
        uint64_t expected = since.oldest;
        for (const Reply& reply : since.replies) {
          if (reply.seq != expected++ || !whole(reply)) ++bad;
          bytes += ReplyHistory::replyBytes(reply);
        }
        if (!since.replies.empty() && since.replies.back().seq != since.newest) ++bad;
        if (since.replies.size() > kKept || bytes > budget) ++bad;
        if (since.oldest > 1 && since.replies.size() < kKept) ++bounded_by_bytes;
        if (since.replies.size() == kKept) ++bounded_by_count;
      }
    });
  }
  std::thread statistics([&] {
    uint64_t newest = 0;
    while (!done.load()) {
      const uint64_t now = history.newest();
      if (now < newest || history.size() > kKept || history.bytes() > budget) ++bad;
      newest = now;
    }
  });
  std::thread control([&history] { addAll(history); });
  control.join();
  done = true;
  for (std::thread& t : spinners) t.join();
  statistics.join();
  EXPECT_EQ(bad.load(), 0);
  EXPECT_GT(bounded_by_bytes.load(), 0);  // both bounds were exercised
  EXPECT_GT(bounded_by_count.load(), 0);
  EXPECT_EQ(history.since(kReplies - 1).replies.size(), 1u);
}

}  // namespace
}  // namespace yamabico_leg
