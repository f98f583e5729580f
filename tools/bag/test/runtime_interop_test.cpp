// pronk-record / pronk-replay against real pronk::services nodes with the generated
// pronk_msgs types (run inside its own network namespace): typed publishers are
// recorded, the recorded CDR deserializes to the published values, and a typed
// runtime subscription receives the replayed messages.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cstdio>

#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>

#include "pronk/bag/reader.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/testing/child_process.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

using pronk::testing::spawnProcess;
using pronk::testing::waitExit;  // exit code, 128 + signal, -1 after the timeout (killed)

template <class PubSub, class Msg>
bool deserialize(const std::vector<uint8_t>& cdr, Msg* out) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t p(static_cast<uint32_t>(cdr.size()));
  std::memcpy(p.data, cdr.data(), cdr.size());
  p.length = static_cast<uint32_t>(cdr.size());
  return type.deserialize(&p, out);
}

}  // namespace

TEST(BagRuntimeInterop, RecordTypedNodesAndReplayIntoTypedSubscription) {
  const fs::path bag =
      fs::temp_directory_path() / ("pronk_bag_interop_" + std::to_string(::getpid()));
  fs::remove_all(bag);
  std::vector<uint64_t> recorded_seq;
  {
    pronk::services::Node node("interop_publisher");
    auto plan_pub =
        node.createPublisher<pronk_msgs::msg::Plan>("/pronk/plan", pronk::services::Qos::Latched());
    auto js_pub = node.createPublisher<pronk_msgs::msg::JointState>(
        "/pronk/joint_states", pronk::services::Qos::SensorData());
    pronk_msgs::msg::Plan plan;
    plan.format("pronk.plan/1");
    plan.case_name("elastic");
    plan.n_nodes(150);
    ASSERT_TRUE(plan_pub->publish(plan));

    const pid_t rec = spawnProcess({PRONK_RECORD_EXE, "-o", bag.string()});
    ASSERT_TRUE(js_pub->waitForSubscriptions(1, 10s));
    ASSERT_TRUE(plan_pub->waitForSubscriptions(1, 10s));
    std::this_thread::sleep_for(200ms);
    pronk_msgs::msg::JointState js;
    for (uint64_t i = 0; i < 150; ++i) {
      js.stamp(pronk::services::toTimeMsg(pronk::services::nowNs()));
      js.seq(i);
      js.position()[0] = 0.01 * static_cast<double>(i);
      js.spring_torque()[11] = -2.5;
      js_pub->publish(js);
      std::this_thread::sleep_for(3ms);
    }
    std::this_thread::sleep_for(300ms);
    kill(rec, SIGINT);
    ASSERT_EQ(waitExit(rec, 10s), 0);
  }

  pronk::bag::Reader reader(bag.string());
  ASSERT_NE(reader.topic("/pronk/joint_states"), nullptr);
  EXPECT_EQ(reader.topic("/pronk/joint_states")->type, "pronk_msgs/msg/JointState");
  EXPECT_EQ(reader.topic("/pronk/joint_states")->offered_qos.at(0).reliability,
            pronk::bag::QosProfile::kBestEffort);
  EXPECT_EQ(reader.topic("/pronk/plan")->offered_qos.at(0).durability,
            pronk::bag::QosProfile::kTransientLocal);
  int plans = 0;
  for (const auto& m : reader.readAll()) {
    ASSERT_GE(m.data.size(), 4u);
    EXPECT_EQ(m.data[0], 0x00);
    EXPECT_EQ(m.data[1], 0x01);  // CDR little endian encapsulation
    if (m.topic == "/pronk/joint_states") {
      pronk_msgs::msg::JointState js;
      ASSERT_TRUE((deserialize<pronk_msgs::msg::JointStatePubSubType>(m.data, &js)));
      EXPECT_DOUBLE_EQ(js.position()[0], 0.01 * static_cast<double>(js.seq()));
      EXPECT_DOUBLE_EQ(js.spring_torque()[11], -2.5);
      if (!recorded_seq.empty()) {
        EXPECT_GT(js.seq(), recorded_seq.back());
      }
      recorded_seq.push_back(js.seq());
    } else if (m.topic == "/pronk/plan") {
      pronk_msgs::msg::Plan p;
      ASSERT_TRUE((deserialize<pronk_msgs::msg::PlanPubSubType>(m.data, &p)));
      EXPECT_EQ(p.case_name(), "elastic");
      EXPECT_EQ(p.n_nodes(), 150);
      ++plans;
    }
  }
  EXPECT_EQ(plans, 1);
  // Best effort may drop under load: order and content are checked above, the count is a figure.
  EXPECT_GE(recorded_seq.size(), 1u);
  std::printf("best effort: %zu of 150 /pronk/joint_states messages recorded\n",
              recorded_seq.size());

  // Replay into typed runtime subscriptions with the publishers' presets.
  std::mutex mutex;
  std::vector<uint64_t> replayed_seq;
  std::vector<std::string> replayed_plans;
  pronk::services::Node node("interop_subscriber");
  auto js_sub = node.createSubscription<pronk_msgs::msg::JointState>(
      "/pronk/joint_states", pronk::services::Qos::SensorData(),
      [&](const pronk_msgs::msg::JointState& m) {
        std::lock_guard<std::mutex> lock(mutex);
        replayed_seq.push_back(m.seq());
      });
  auto plan_sub = node.createSubscription<pronk_msgs::msg::Plan>(
      "/pronk/plan", pronk::services::Qos::Latched(), [&](const pronk_msgs::msg::Plan& m) {
        std::lock_guard<std::mutex> lock(mutex);
        replayed_plans.push_back(m.case_name());
      });
  const pid_t play =
      spawnProcess({PRONK_REPLAY_EXE, bag.string(), "--wait-for-subscribers", "--delay", "0.3"});
  ASSERT_EQ(waitExit(play, 20s), 0);
  std::this_thread::sleep_for(300ms);
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(replayed_plans, std::vector<std::string>{"elastic"});
  // SensorData = best effort, keep last 5: a loaded machine may drop some; order must hold.
  EXPECT_GE(replayed_seq.size(), 1u);
  std::printf("best effort: %zu of %zu recorded messages replayed\n", replayed_seq.size(),
              recorded_seq.size());
  EXPECT_TRUE(std::includes(recorded_seq.begin(), recorded_seq.end(), replayed_seq.begin(),
                            replayed_seq.end()))
      << "replayed messages out of order or not from the bag";
  fs::remove_all(bag);
}

// The runtime's optional QoS policies survive a recording: a publisher's deadline, lifespan and
// liveliness lease are stored in the bag (rmw {sec, nsec}) and the replayer offers them again
// (seen in the subscriber's graph).
TEST(BagRuntimeInterop, DeadlineLifespanLivelinessRecordedAndReplayed) {
  const fs::path bag =
      fs::temp_directory_path() / ("pronk_bag_interop_qos_" + std::to_string(::getpid()));
  fs::remove_all(bag);
  pronk::services::Qos offered = pronk::services::Qos::Default();
  offered.deadline = 500ms;
  offered.lifespan = 2500ms;
  offered.liveliness_lease_duration = 3s;
  {
    pronk::services::Node node("interop_qos_publisher");
    auto pub = node.createPublisher<pronk_msgs::msg::JointState>("/pronk/qos_probe", offered);
    const pid_t rec = spawnProcess({PRONK_RECORD_EXE, "-o", bag.string(), "/pronk/qos_probe"});
    ASSERT_TRUE(pub->waitForSubscriptions(1, 10s));
    pronk_msgs::msg::JointState js;
    for (uint64_t i = 0; i < 30; ++i) {
      js.seq(i);
      pub->publish(js);
      std::this_thread::sleep_for(10ms);
    }
    std::this_thread::sleep_for(300ms);
    kill(rec, SIGINT);
    ASSERT_EQ(waitExit(rec, 10s), 0);
  }
  pronk::bag::Reader reader(bag.string());
  const auto* topic = reader.topic("/pronk/qos_probe");
  ASSERT_NE(topic, nullptr);
  ASSERT_EQ(topic->offered_qos.size(), 1u);
  const auto& q = topic->offered_qos[0];
  EXPECT_EQ(q.reliability, pronk::bag::QosProfile::kReliable);
  EXPECT_EQ(q.deadline.sec, 0);
  EXPECT_EQ(q.deadline.nsec, 500000000);
  EXPECT_EQ(q.lifespan.sec, 2);
  EXPECT_EQ(q.lifespan.nsec, 500000000);
  EXPECT_EQ(q.liveliness_lease_duration.sec, 3);
  EXPECT_EQ(q.liveliness_lease_duration.nsec, 0);
  EXPECT_EQ(reader.readAll().size(), 30u);  // reliable: all of them

  // The replayer's writer offers the recorded policies again.
  pronk::services::Node node("interop_qos_subscriber");
  auto sub = node.createSubscription<pronk_msgs::msg::JointState>(
      "/pronk/qos_probe", pronk::services::Qos::Default(), nullptr);
  const pid_t play = spawnProcess({PRONK_REPLAY_EXE, bag.string(), "--delay", "1.0"});
  pronk::services::EndpointInfo writer;
  const bool seen = node.context().graph().waitForWriter("rt/pronk/qos_probe", 10000ms, &writer);
  EXPECT_EQ(waitExit(play, 20s), 0);
  ASSERT_TRUE(seen) << "the replayer's writer was not discovered";
  EXPECT_EQ(writer.qos.deadline, offered.deadline);
  EXPECT_EQ(writer.qos.lifespan, offered.lifespan);
  EXPECT_EQ(writer.qos.liveliness_lease_duration, offered.liveliness_lease_duration);
  EXPECT_EQ(writer.qos.reliability, pronk::services::Reliability::kReliable);
  fs::remove_all(bag);
}
