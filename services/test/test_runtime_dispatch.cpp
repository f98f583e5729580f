// NodeOptions::dispatch: kExecutor runs callbacks on the node's executor thread; kInline runs
// them on the delivering thread when the node is idle, never nested. In one process Fast DDS
// delivers intra-process, synchronously on the publishing thread, which makes the delivering
// thread observable: with kInline the callback has run before publish() returns, on the caller.
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "pronk/services/runtime.hpp"

using namespace std::chrono_literals;
using pronk_msgs::msg::JointState;

namespace {

pronk::services::NodeOptions options(pronk::services::Dispatch d) {
  pronk::services::NodeOptions o;
  o.dispatch = d;
  return o;
}

struct Seen {
  std::mutex m;
  std::condition_variable cv;
  int count = 0;
  std::thread::id thread;
  void record() {
    std::lock_guard<std::mutex> lock(m);
    ++count;
    thread = std::this_thread::get_id();
    cv.notify_all();
  }
  bool waitFor(int n) {
    std::unique_lock<std::mutex> lock(m);
    return cv.wait_for(lock, 5s, [&] { return count >= n; });
  }
};

TEST(Dispatch, ExecutorRunsCallbacksOnTheExecutorThread) {
  pronk::services::Node node("dispatch_executor", options(pronk::services::Dispatch::kExecutor));
  Seen seen;
  auto sub = node.createSubscription<JointState>("/dispatch/a", pronk::services::Qos::Default(),
                                                 [&](const JointState&) { seen.record(); });
  auto pub = node.createPublisher<JointState>("/dispatch/a", pronk::services::Qos::Default());
  ASSERT_TRUE(pub->waitForSubscriptions(1, 5s));
  ASSERT_TRUE(pub->publish(JointState()));
  ASSERT_TRUE(seen.waitFor(1));
  EXPECT_NE(seen.thread, std::this_thread::get_id());
}

TEST(Dispatch, InlineRunsOnTheDeliveringThreadAndNeverNests) {
  pronk::services::Node node("dispatch_inline", options(pronk::services::Dispatch::kInline));
  Seen a, b;
  std::atomic<int> running{0}, max_running{0};
  std::shared_ptr<pronk::services::Publisher<JointState>> pub_b;
  auto enter = [&] {
    const int r = ++running;
    int m = max_running.load();
    while (r > m && !max_running.compare_exchange_weak(m, r)) {
    }
  };
  auto sub_a = node.createSubscription<JointState>("/dispatch/a", pronk::services::Qos::Default(),
                                                   [&](const JointState&) {
                                                     enter();
                                                     pub_b->publish(JointState());  // same node
                                                     std::this_thread::sleep_for(20ms);
                                                     a.record();
                                                     --running;
                                                   });
  auto sub_b = node.createSubscription<JointState>("/dispatch/b", pronk::services::Qos::Default(),
                                                   [&](const JointState&) {
                                                     enter();
                                                     b.record();
                                                     --running;
                                                   });
  auto pub_a = node.createPublisher<JointState>("/dispatch/a", pronk::services::Qos::Default());
  pub_b = node.createPublisher<JointState>("/dispatch/b", pronk::services::Qos::Default());
  ASSERT_TRUE(pub_a->waitForSubscriptions(1, 5s));
  ASSERT_TRUE(pub_b->waitForSubscriptions(1, 5s));
  ASSERT_TRUE(pub_a->publish(JointState()));
  {
    std::lock_guard<std::mutex> lock(a.m);
    EXPECT_EQ(a.count, 1) << "inline callback had not run when publish() returned";
    EXPECT_EQ(a.thread, std::this_thread::get_id());
  }
  ASSERT_TRUE(b.waitFor(1));
  EXPECT_NE(b.thread, std::this_thread::get_id()) << "nested delivery must go to the executor";
  EXPECT_EQ(max_running.load(), 1) << "two callbacks of one node ran at once";
}

}  // namespace
