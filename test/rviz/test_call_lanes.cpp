// CallLanes (src/rviz/call_lanes.h): the panel's service calls in order per lane; a call that
// hangs (a node that is alive but stuck: roscpp's calls have no timeout) holds up only its own
// lane. A hung call is a job blocked on a promise the test fulfils. The bounds below (10 s) are
// deadlines for something that happens at once, not timings: a failure means "never".
#include "call_lanes.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace yamabico_leg {
namespace panel {
namespace {

constexpr std::chrono::seconds kNever{10};

// A call that hangs until released.
struct HungCall {
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::promise<void> entered;
  std::promise<void> left;
  std::function<void()> job() {
    return [this] {
      entered.set_value();
      released.wait();
      left.set_value();
    };
  }
};

// True once the current lane runs nothing (the lane's thread clears it right after a job returns).
bool noneRunningSoon(const CallLanes& lanes) {
  const auto deadline = std::chrono::steady_clock::now() + kNever;
  while (lanes.running().has_value() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return !lanes.running().has_value();
}

TEST(CallLanes, JobsOfALaneRunInTheOrderPosted) {
  CallLanes lanes;
  std::mutex mutex;
  std::vector<int> order;
  std::promise<void> last;
  for (int i = 1; i <= 5; ++i) {
    lanes.post(1, "job", [&, i] {
      std::lock_guard<std::mutex> lock(mutex);
      order.push_back(i);
      if (i == 5) last.set_value();
    });
  }
  ASSERT_EQ(last.get_future().wait_for(kNever), std::future_status::ready);
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(order, (std::vector<int>{1, 2, 3, 4, 5}));
}

// The finding: one worker thread for all calls, so a call hung on one leg held up every call the
// panel made after it, also to another leg (namespace) it was switched to.
TEST(CallLanes, ANewLaneIsNotHeldUpByACallHungOnTheOldOne) {
  HungCall hung;
  {
    CallLanes lanes;
    lanes.post(1, "/robot1/leg/execute", hung.job());
    ASSERT_EQ(hung.entered.get_future().wait_for(kNever), std::future_status::ready);
    std::promise<void> ran;
    lanes.post(2, "/robot2/leg/execute", [&] { ran.set_value(); });
    EXPECT_EQ(ran.get_future().wait_for(kNever), std::future_status::ready)
        << "the call to the new lane waited for the hung one";
    // What runs is the current lane's: the hung call of the retired lane is not reported.
    EXPECT_TRUE(noneRunningSoon(lanes));
    hung.release.set_value();
  }
  EXPECT_EQ(hung.left.get_future().wait_for(kNever), std::future_status::ready);
}

TEST(CallLanes, WaitingJobsOfARetiredLaneAreDropped) {
  HungCall hung;
  std::atomic<bool> dropped_ran{false};
  CallLanes lanes;
  lanes.post(1, "a", hung.job());
  ASSERT_EQ(hung.entered.get_future().wait_for(kNever), std::future_status::ready);
  lanes.post(1, "b", [&] { dropped_ran = true; });  // waits behind the hung call
  std::promise<void> ran;
  lanes.post(2, "c", [&] { ran.set_value(); });  // retires lane 1
  ASSERT_EQ(ran.get_future().wait_for(kNever), std::future_status::ready);
  hung.release.set_value();
  ASSERT_EQ(hung.left.get_future().wait_for(kNever), std::future_status::ready);
  // Had "b" been kept, lane 1's thread would run it right after "a" left.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_FALSE(dropped_ran) << "a job of the retired lane ran";
}

TEST(CallLanes, RunningTellsTheLabelOfTheCurrentLanesCallAndItsAge) {
  HungCall hung;
  CallLanes lanes;
  EXPECT_FALSE(lanes.running().has_value());
  lanes.post(7, "/leg/execute", hung.job());
  ASSERT_EQ(hung.entered.get_future().wait_for(kNever), std::future_status::ready);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const std::optional<RunningCall> call = lanes.running();
  ASSERT_TRUE(call.has_value());
  EXPECT_EQ(call->label, "/leg/execute");
  EXPECT_GE(call->seconds, 0.05);
  hung.release.set_value();
  ASSERT_EQ(hung.left.get_future().wait_for(kNever), std::future_status::ready);
  // "running" ends right after the job returns, under the lane's lock.
  EXPECT_TRUE(noneRunningSoon(lanes));
}

// rviz's exit with a call hung: the destructor gives up after kExitWait instead of hanging rviz.
TEST(CallLanes, DestructionDoesNotWaitForEverForAHungCall) {
  auto hung = std::make_shared<HungCall>();
  auto lanes = std::make_unique<CallLanes>();
  lanes->post(1, "/leg/execute", [hung] { hung->job()(); });
  ASSERT_EQ(hung->entered.get_future().wait_for(kNever), std::future_status::ready);
  std::promise<void> destroyed;
  std::thread destroyer([&] {
    lanes.reset();
    destroyed.set_value();
  });
  EXPECT_EQ(destroyed.get_future().wait_for(kNever), std::future_status::ready);
  hung->release.set_value();  // the lane's thread ends on its own
  destroyer.join();
  EXPECT_EQ(hung->left.get_future().wait_for(kNever), std::future_status::ready);
}

}  // namespace
}  // namespace panel
}  // namespace yamabico_leg
