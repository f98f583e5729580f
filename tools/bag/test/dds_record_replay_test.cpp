// Live DDS test (run inside its own network namespace): pronk-record records
// traffic from publishers with different QoS, pronk-replay republishes it, and
// the replayed messages equal the recorded and the published ones byte for byte
// and in order. A bag whose recorder was killed with SIGKILL opens and replays.
// The test's own publishers and subscribers are pronk::services generic endpoints.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

#include "pronk/bag/reader.hpp"
#include "pronk/services/generic.hpp"
#include "pronk/services/node.hpp"
#include "pronk/testing/child_process.hpp"

namespace fs = std::filesystem;
using namespace pronk::bag;
namespace services = pronk::services;
using Clock = std::chrono::steady_clock;

namespace {

const std::string kJointType = "pronk_msgs::msg::dds_::JointState_";
const std::string kBaseType = "pronk_msgs::msg::dds_::BaseState_";
const std::string kPlanType = "pronk_msgs::msg::dds_::Plan_";

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("pronk_dds_bag_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

std::vector<uint8_t> payload(uint32_t tag, uint32_t i, size_t n) {
  std::vector<uint8_t> v = {0x00, 0x01, 0x00, 0x00};
  for (int b = 0; b < 4; ++b) v.push_back(static_cast<uint8_t>(tag >> (8 * b)));
  for (int b = 0; b < 4; ++b) v.push_back(static_cast<uint8_t>(i >> (8 * b)));
  for (size_t k = 0; k < n; ++k) v.push_back(static_cast<uint8_t>(i + 3 * k));
  return v;
}

using namespace std::chrono_literals;
using pronk::testing::spawnProcess;
using pronk::testing::waitExit;  // exit code, 128 + signal, -1 after the timeout (killed)

template <class F>
bool waitFor(F cond, double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return cond();
}

const services::Qos kReliable = services::Qos::Default();
const services::Qos kBestEffort = services::Qos::Default().bestEffort();
const services::Qos kLatched = services::Qos::Latched();

// Generic (serialized) endpoints on the ROS topic `topic` of the test process's node.
std::unique_ptr<services::GenericPublisher> writer(const services::Node& node,
                                                   const std::string& topic,
                                                   const std::string& type,
                                                   const services::Qos& qos) {
  return std::make_unique<services::GenericPublisher>(node, topic, type, qos);
}

bool write(services::GenericPublisher& w, const std::vector<uint8_t>& data) {
  return w.publish(data);
}

// Collects what arrives on a topic, with arrival times.
struct Sink {
  std::mutex mutex;
  std::vector<std::vector<uint8_t>> data;
  std::vector<Clock::time_point> when;
  std::unique_ptr<services::GenericSubscription> reader;
  void subscribe(const services::Node& node, const std::string& topic, const std::string& type,
                 const services::Qos& qos) {
    reader = std::make_unique<services::GenericSubscription>(node, topic, type, qos, callback());
  }
  services::GenericSubscription::Callback callback() {
    return [this](const services::SerializedMessage& m) {
      std::lock_guard<std::mutex> lock(mutex);
      data.push_back(m.data);
      when.push_back(Clock::now());
    };
  }
  size_t size() {
    std::lock_guard<std::mutex> lock(mutex);
    return data.size();
  }
};

std::map<std::string, std::vector<std::vector<uint8_t>>> byTopic(
    const std::vector<BagMessage>& msgs) {
  std::map<std::string, std::vector<std::vector<uint8_t>>> out;
  for (const auto& m : msgs) out[m.topic].push_back(m.data);
  return out;
}

// "" when equal, else a short description of the first difference (no byte dumps).
std::string diff(const std::vector<std::vector<uint8_t>>& got,
                 const std::vector<std::vector<uint8_t>>& want) {
  for (size_t i = 0; i < std::min(got.size(), want.size()); ++i) {
    if (got[i] != want[i]) {
      size_t b = 0;
      while (b < std::min(got[i].size(), want[i].size()) && got[i][b] == want[i][b]) ++b;
      return "message " + std::to_string(i) + " differs (" + std::to_string(got[i].size()) +
             " vs " + std::to_string(want[i].size()) + " bytes, first at byte " +
             std::to_string(b) + ")";
    }
  }
  if (got.size() != want.size())
    return std::to_string(got.size()) + " messages, expected " + std::to_string(want.size());
  return "";
}

// Fast DDS 2.9 pads a DATA payload to a multiple of 4 bytes (zeros, encapsulation
// options left 0) and the receiver sees the padded length, as rmw_fastrtps and
// thus rosbag2 do. CDR readers ignore the trailing bytes.
std::vector<std::vector<uint8_t>> aligned4(std::vector<std::vector<uint8_t>> v) {
  for (auto& m : v) m.resize((m.size() + 3) / 4 * 4, 0);
  return v;
}

}  // namespace

TEST(BagDds, RecordReplayMessageByMessage) {
  const fs::path bag = scratch("live_bag");
  std::vector<std::vector<uint8_t>> sent_joint, sent_base;
  const auto plan_msg = payload(3, 0, 300);
  {
    services::Node pub("test_publisher");
    auto joint = writer(pub, "/joint_states", kJointType, services::Qos(kReliable).keepLast(1000));
    auto base = writer(pub, "/base_state", kBaseType, kBestEffort);
    auto plan = writer(pub, "/plan", kPlanType, kLatched);
    ASSERT_TRUE(write(*plan, plan_msg));  // latched, before the recorder exists

    const pid_t rec = spawnProcess({PRONK_RECORD_EXE, "-o", bag.string()});
    ASSERT_TRUE(waitFor(
        [&] {
          return joint->matchedSubscriptions() > 0 && base->matchedSubscriptions() > 0 &&
                 plan->matchedSubscriptions() > 0;
        },
        10.0))
        << "recorder did not subscribe";
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    for (uint32_t i = 0; i < 200; ++i) {
      sent_joint.push_back(payload(1, i, 100 + i % 50));
      ASSERT_TRUE(write(*joint, sent_joint.back()));
      if (i % 2 == 0) {
        sent_base.push_back(payload(2, i, 60));
        write(*base, sent_base.back());
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(3));
    }
    joint->waitForAcknowledgments(std::chrono::seconds(2));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    kill(rec, SIGINT);
    ASSERT_EQ(waitExit(rec, 10s), 0) << "recorder did not exit cleanly on SIGINT";
  }

  Reader reader(bag.string());
  const auto recorded = reader.readAll();
  auto rec = byTopic(recorded);
  EXPECT_EQ(diff(rec["/joint_states"], aligned4(sent_joint)),
            "");                       // reliable: every message, in order
  ASSERT_EQ(rec["/plan"].size(), 1u);  // the latched sample, from the writer's history
  EXPECT_TRUE(rec["/plan"][0] == plan_msg);
  // Best effort may drop under load (no count to assert): in order, nothing invented.
  ASSERT_GE(rec["/base_state"].size(), 1u);
  std::printf("best effort: %zu of %zu /base_state messages recorded\n", rec["/base_state"].size(),
              sent_base.size());
  EXPECT_TRUE(std::includes(
      sent_base.begin(), sent_base.end(), rec["/base_state"].begin(), rec["/base_state"].end(),
      [](const auto& a, const auto& b) { return a[8] + 256 * a[9] < b[8] + 256 * b[9]; }));
  ASSERT_NE(reader.topic("/plan"), nullptr);
  EXPECT_EQ(reader.topic("/plan")->type, "pronk_msgs/msg/Plan");
  EXPECT_EQ(reader.topic("/plan")->offered_qos.at(0).durability, QosProfile::kTransientLocal);
  EXPECT_EQ(reader.topic("/base_state")->offered_qos.at(0).reliability, QosProfile::kBestEffort);
  EXPECT_EQ(reader.topic("/joint_states")->offered_qos.at(0).reliability, QosProfile::kReliable);

  // Replay at half speed into fresh subscribers.
  Sink joint_sink, base_sink, plan_sink;
  services::Node sub("test_subscriber");
  joint_sink.subscribe(sub, "/joint_states", kJointType, services::Qos(kReliable).keepLast(1000));
  base_sink.subscribe(sub, "/base_state", kBaseType, services::Qos(kBestEffort).keepLast(1000));
  plan_sink.subscribe(sub, "/plan", kPlanType, services::Qos(kLatched).keepLast(10));
  const pid_t play = spawnProcess({PRONK_REPLAY_EXE, bag.string(), "--rate", "0.5",
                                   "--wait-for-subscribers", "--delay", "0.3"});
  ASSERT_EQ(waitExit(play, 60s), 0);
  waitFor([&] { return joint_sink.size() >= rec["/joint_states"].size(); }, 30.0);
  {
    std::lock_guard<std::mutex> lock(joint_sink.mutex);
    EXPECT_EQ(diff(joint_sink.data, rec["/joint_states"]), "");
    // Recorded timing, scaled by the rate.
    const auto& j = reader.readAll();
    int64_t t_first = 0, t_last = 0;
    for (const auto& m : j) {
      if (m.topic != "/joint_states") continue;
      if (!t_first) t_first = m.timestamp_ns;
      t_last = m.timestamp_ns;
    }
    const double bag_span_s = 1e-9 * static_cast<double>(t_last - t_first);
    const double play_span_s =
        std::chrono::duration<double>(joint_sink.when.back() - joint_sink.when.front()).count();
    EXPECT_GT(bag_span_s, 0.5);
    // Recorded timing scaled by the rate. A loaded machine can only make the replay late (longer),
    // never early, so the check is one-sided: at rate 0.5 the replay must take at least ~2x the
    // recording (an ignored or inverted rate gives 1x or 0.5x). The ratio is printed as a figure.
    EXPECT_GE(play_span_s, 0.75 * 2.0 * bag_span_s);
    std::printf("replay at rate 0.5: %.3f s for a %.3f s recording (ratio %.3f, ideal 2)\n",
                play_span_s, bag_span_s, play_span_s / bag_span_s);
  }
  {
    std::lock_guard<std::mutex> lock(plan_sink.mutex);
    ASSERT_EQ(plan_sink.data.size(), 1u);
    EXPECT_TRUE(plan_sink.data[0] == plan_msg);
  }
  EXPECT_GE(base_sink.size(), 1u);  // best effort: order checked above, count is load-dependent

  // Only the listed topics.
  Sink only_plan;
  // transient local: receives the latched sample even if it matches after the write
  only_plan.subscribe(sub, "/plan", kPlanType, services::Qos(kLatched).keepLast(10));
  const size_t joints_before = joint_sink.size();
  const pid_t play2 = spawnProcess({PRONK_REPLAY_EXE, bag.string(), "--wait-for-subscribers",
                                    "--delay", "0.3", "--topics", "/plan"});
  ASSERT_EQ(waitExit(play2, 20s), 0);
  EXPECT_TRUE(waitFor([&] { return only_plan.size() == 1; }, 2.0));
  EXPECT_EQ(joint_sink.size(), joints_before);

  // --loop repeats the bag until SIGINT.
  const pid_t play3 = spawnProcess({PRONK_REPLAY_EXE, bag.string(), "--loop", "--rate", "4",
                                    "--delay", "0.5", "--topics", "/joint_states"});
  const size_t per_pass = rec["/joint_states"].size();
  EXPECT_TRUE(waitFor([&] { return joint_sink.size() >= joints_before + 2 * per_pass + 10; }, 8.0))
      << joint_sink.size() - joints_before << " messages, one pass has " << per_pass;
  kill(play3, SIGINT);
  EXPECT_EQ(waitExit(play3, 10s), 0);
  // A complete pass, byte for byte and in order, must follow the first (possibly
  // partial, while discovery completes) one.
  std::lock_guard<std::mutex> lock(joint_sink.mutex);
  const auto& want = rec["/joint_states"];
  const auto begin = joint_sink.data.begin() + static_cast<std::ptrdiff_t>(joints_before) + 1;
  const auto found = std::search(begin, joint_sink.data.end(), want.begin(), want.end());
  EXPECT_TRUE(found != joint_sink.data.end())
      << "no complete pass of the bag among the looped messages";
}

TEST(BagDds, CrashedRecordingOpensAndReplays) {
  const fs::path bag = scratch("crash_bag");
  // This test also runs every participant (ours and the children) loopback-only.
  ::setenv("PRONK_LOCALHOST_ONLY", "1", 1);
  std::atomic<bool> stop{false};
  std::atomic<uint32_t> count{0};
  {
    services::Node pub("test_publisher");
    auto joint = writer(pub, "/joint_states", kJointType, services::Qos(kReliable).keepLast(1000));
    const pid_t rec = spawnProcess({PRONK_RECORD_EXE, "-o", bag.string(), "/joint_states"});
    ASSERT_TRUE(waitFor([&] { return joint->matchedSubscriptions() > 0; }, 10.0));
    std::thread t([&] {
      for (uint32_t i = 0; !stop; ++i) {
        const auto p = payload(1, i, 200);
        write(*joint, p);
        count = i + 1;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    });
    // Wait for the event, not for time: the recorder has committed >= 300 messages (the live
    // bag is readable from another connection in WAL mode); then kill it mid-stream.
    size_t committed_seen = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (committed_seen < 300 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      try {
        committed_seen = Reader(bag.string()).readAll().size();
      } catch (const std::exception&) {
        // not created yet
      }
    }
    kill(rec, SIGKILL);
    EXPECT_EQ(waitExit(rec, 5s), 128 + SIGKILL);
    stop = true;
    t.join();
    ASSERT_GE(committed_seen, 300u) << "the recorder committed too little in 60 s";

    Reader reader(bag.string());
    const auto msgs = reader.readAll();
    ASSERT_GE(msgs.size(), committed_seen) << "lost committed messages";
    EXPECT_LE(msgs.size(), count.load());
    for (size_t i = 0; i < msgs.size(); ++i)
      ASSERT_TRUE(msgs[i].data == payload(1, static_cast<uint32_t>(i), 200)) << i;
  }

  Reader reader(bag.string());
  const auto recorded = byTopic(reader.readAll())["/joint_states"];
  Sink sink;
  services::Node sub("test_subscriber");
  sink.subscribe(sub, "/joint_states", kJointType, services::Qos(kReliable).keepLast(1000));
  const pid_t play = spawnProcess(
      {PRONK_REPLAY_EXE, bag.string(), "--rate", "4", "--wait-for-subscribers", "--delay", "0.3"});
  ASSERT_EQ(waitExit(play, 20s), 0);
  waitFor([&] { return sink.size() >= recorded.size(); }, 3.0);
  std::lock_guard<std::mutex> lock(sink.mutex);
  EXPECT_EQ(diff(sink.data, recorded), "");
}

TEST(BagDds, BadArgumentsExitWithCode2) {
  EXPECT_EQ(waitExit(spawnProcess({PRONK_RECORD_EXE, "--bogus"}), 5s), 2);
  EXPECT_EQ(waitExit(spawnProcess({PRONK_RECORD_EXE, "--duration", "-1"}), 5s), 2);
  EXPECT_EQ(waitExit(spawnProcess({PRONK_REPLAY_EXE}), 5s), 2);
  EXPECT_EQ(waitExit(spawnProcess({PRONK_REPLAY_EXE, "/nonexistent/bag"}), 5s), 2);
  EXPECT_EQ(waitExit(spawnProcess({PRONK_REPLAY_EXE, "x", "--rate", "0"}), 5s), 2);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  std::error_code ec;
  fs::remove_all(fs::temp_directory_path() / ("pronk_dds_bag_" + std::to_string(::getpid())), ec);
  return rc;
}
