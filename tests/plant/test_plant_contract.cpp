// One plant contract, two plants: the same command / feedforward / e-stop script, published
// once, drives both plant nodes at the same time, in this process, inside a private network
// namespace:
//   sim     pronk::sim::SimPlantNode (pronk-sim-node realtime), rtf 1, sim/config/default.yaml
//   bridge  pronk::hw_bridge::HwBridgeNode --backend virtual: the bridge on the emulated drives
//           (pronk::hw_bridge::emulatedMotors(calib)), hw_bridge/config/vcan_4bus.yaml
// and compares what they report on /pronk/diagnostics after each step: the same commands
// rejected, the same profiles rejected by the same reason, started, or expired, the same plant
// mode (running / damping / e-stop), the watchdog on both.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "hw_bridge_node.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/services/plant_msgs.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/services/topics.hpp"
#include "pronk/testing/wait_for.hpp"
#include "sim_plant_node.hpp"

using namespace std::chrono_literals;
using namespace pronk;
namespace FfC = pronk_msgs::msg::FeedforwardProfile_Constants;

namespace {

constexpr double kWatchdog_s = 0.2;  // both plants (loaded 2-core machine: no spurious trips)

/// vcan_4bus.yaml with the test's watchdog and a long e-stop wait (discovery on a loaded box).
std::string bridgeCalibration() {
  const std::string src = std::string(PRONK_SOURCE_DIR) + "/hw_bridge/config/vcan_4bus.yaml";
  const std::string dst = std::string(PRONK_WORK_DIR) + "/plant_contract_vcan_4bus.yaml";
  std::ifstream in(src);
  std::ofstream out(dst);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("  estop_wait_s:") == 0) line = "  estop_wait_s: 10.0";
    if (line.find("  watchdog_timeout_s:") == 0)
      line = "  watchdog_timeout_s: " + std::to_string(kWatchdog_s);
    out << line << "\n";
  }
  return dst;
}

using pronk::testing::waitFor;

/// The operator / learner side: one publisher per input topic, the latest diagnostics per plant.
class Script {
 public:
  Script() : node_("plant_contract_script") {
    cmd_pub_ = node_.createPublisher<pronk_msgs::msg::JointCommand>(services::topic::kJointCommand,
                                                                    services::topic::commands());
    ff_pub_ = node_.createPublisher<pronk_msgs::msg::FeedforwardProfile>(
        services::topic::kFeedforward, services::topic::latched());
    estop_pub_ = node_.createPublisher<pronk_msgs::msg::EStop>(services::topic::kEstop,
                                                               services::topic::latched());
    diag_sub_ = node_.createSubscription<pronk_msgs::msg::Diagnostics>(
        services::topic::kDiagnostics, services::topic::commands(),
        [this](const pronk_msgs::msg::Diagnostics& m) {
          std::lock_guard<std::mutex> lk(mu_);
          auto& d = diag_[m.component_name()];
          d.clear();
          for (const auto& v : m.values()) d[v.key()] = v.value();
        });
    estop(false);  // the pendant's latched state from the start
  }
  ~Script() { streamCommands(false); }

  /// Hips held (Kp 60, Kd 1), legs passive at the rest posture, at 100 Hz.
  void streamCommands(bool on) {
    if (on && !streaming_) {
      streaming_ = true;
      thread_ = std::thread([this] {
        JointCommand c;
        for (int j = 0; j < kNumJoints; ++j) {
          const int k = j % kJointsPerLeg;
          if (k == kHip) {
            c.kp_Nm_per_rad[j] = 60.0;
            c.kd_Nms_per_rad[j] = 1.0;
          }
          c.q_rad[j] = k == kThigh ? kRestThighRad : k == kCalf ? kRestCalfRad : 0.0;
        }
        pronk_msgs::msg::JointCommand m = services::toMsg(c);
        std::uint64_t seq = 0;
        while (streaming_) {
          m.seq(++seq);
          m.stamp(services::now());
          cmd_pub_->publish(m);
          std::this_thread::sleep_for(10ms);
        }
      });
    } else if (!on && streaming_) {
      streaming_ = false;
      thread_.join();
    }
  }
  void command(const pronk_msgs::msg::JointCommand& m) { cmd_pub_->publish(m); }
  void feedforward(const pronk_msgs::msg::FeedforwardProfile& m) { ff_pub_->publish(m); }
  void estop(bool engaged) {
    pronk_msgs::msg::EStop e;
    e.stamp(services::now());
    e.engaged(engaged);
    e.source("plant_contract_test");
    e.reason(engaged ? "script" : "");
    estop_pub_->publish(e);
  }

  std::string value(const std::string& plant, const std::string& key) {
    std::lock_guard<std::mutex> lk(mu_);
    auto it = diag_.find(plant);
    if (it == diag_.end()) return "";
    auto v = it->second.find(key);
    return v == it->second.end() ? "" : v->second;
  }
  long count(const std::string& plant, const std::string& key) {
    const std::string v = value(plant, key);
    return v.empty() ? -1 : std::stol(v);
  }
  /// The plant's mode in the contract's words: running, damping, estop, standby, disabled.
  std::string mode(const std::string& plant) {
    const std::string m = value(plant, "mode");
    if (plant == "sim") return m;
    if (m == "fault" && value(plant, "estop") == "1") return "estop";  // FAULT = damping
    return m;
  }
  /// Waits until both plants report `key` = their value at the start + delta.
  bool bothAdvance(const std::string& key, const std::map<std::string, long>& base, long delta) {
    return waitFor(
        [&] {
          return count("sim", key) == base.at("sim") + delta &&
                 count("hw_bridge", key) == base.at("hw_bridge") + delta;
        },
        10s);
  }
  std::map<std::string, long> counts(const std::string& key) {
    return {{"sim", count("sim", key)}, {"hw_bridge", count("hw_bridge", key)}};
  }

 private:
  services::Node node_;
  std::shared_ptr<services::Publisher<pronk_msgs::msg::JointCommand>> cmd_pub_;
  std::shared_ptr<services::Publisher<pronk_msgs::msg::FeedforwardProfile>> ff_pub_;
  std::shared_ptr<services::Publisher<pronk_msgs::msg::EStop>> estop_pub_;
  std::shared_ptr<services::Subscription<pronk_msgs::msg::Diagnostics>> diag_sub_;
  std::mutex mu_;
  std::map<std::string, std::map<std::string, std::string>> diag_;
  std::atomic<bool> streaming_{false};
  std::thread thread_;
};

/// A small valid profile: one Gaussian per sagittal input in a 0.3 s window.
pronk_msgs::msg::FeedforwardProfile profile(std::uint64_t id, std::uint8_t origin,
                                            std::int64_t stamp_ns) {
  pronk_msgs::msg::FeedforwardProfile m;
  m.stamp(services::toTimeMsg(stamp_ns));
  m.profile_id(id);
  m.time_origin(origin);
  m.t_touchdown_s(0.05);
  m.t_takeoff_s(0.3);
  m.variance_s2(4e-4);
  m.means_s({0.1, 0.1, 0.1, 0.1});
  m.weights({0.05, 0.05, 0.05, 0.05});
  return m;
}

TEST(PlantContract, SameScriptSameBehaviourOnSimAndBridge) {
  Script script;
  sim::SimPlantOptions so;
  so.rtf = 1.0;
  so.watchdog_s = kWatchdog_s;
  so.estop_wait_s = 10.0;
  sim::SimPlantNode sim_node(
      sim::loadSimConfig(std::string(PRONK_SOURCE_DIR) + "/sim/config/default.yaml"), so);
  hw_bridge::HwBridgeNodeOptions bo;
  bo.calibration_file = bridgeCalibration();
  bo.backend = "virtual";
  hw_bridge::HwBridgeNode bridge(bo);
  ASSERT_TRUE(sim_node.configure());
  ASSERT_TRUE(bridge.configure());
  ASSERT_TRUE(sim_node.activate());
  ASSERT_TRUE(bridge.activate());
  ASSERT_TRUE(
      waitFor([&] { return script.mode("sim") != "" && script.mode("hw_bridge") != ""; }, 20s))
      << "no /pronk/diagnostics from both plants";
  // Before any command: neither runs (sim: the config's PD, bridge: enabled, damping).
  EXPECT_NE(script.mode("sim"), "running");
  EXPECT_NE(script.mode("hw_bridge"), "running");

  // 1. Fresh commands: both run them.
  script.streamCommands(true);
  ASSERT_TRUE(waitFor(
      [&] { return script.mode("sim") == "running" && script.mode("hw_bridge") == "running"; },
      20s))
      << "sim " << script.mode("sim") << ", bridge " << script.mode("hw_bridge");

  // 2. Bad commands: an unknown mode and a NaN gain, rejected and counted by both.
  auto rej = script.counts("commands_rejected");
  JointCommand c;
  pronk_msgs::msg::JointCommand bad = services::toMsg(c);
  bad.mode(99);
  script.command(bad);
  EXPECT_TRUE(script.bothAdvance("commands_rejected", rej, 1))
      << "sim " << script.count("sim", "commands_rejected") << ", bridge "
      << script.count("hw_bridge", "commands_rejected");
  bad.mode(pronk_msgs::msg::JointCommand_Constants::MODE_PD);
  bad.kd()[4] = std::numeric_limits<double>::quiet_NaN();
  script.command(bad);
  EXPECT_TRUE(script.bothAdvance("commands_rejected", rej, 2));

  // 3. Profiles: each rejected for the same reason by both, or started by both.
  auto shape = script.counts("feedforward_rejected.shape");
  auto p = profile(1, FfC::TIME_ORIGIN_STAMP, services::nowNs());
  p.weights({0.05});  // means / weights lengths differ
  script.feedforward(p);
  EXPECT_TRUE(script.bothAdvance("feedforward_rejected.shape", shape, 1));

  auto origin = script.counts("feedforward_rejected.time_origin");
  script.feedforward(profile(2, 7, services::nowNs()));
  EXPECT_TRUE(script.bothAdvance("feedforward_rejected.time_origin", origin, 1));

  auto start = script.counts("feedforward_rejected.start_time");
  script.feedforward(profile(3, FfC::TIME_ORIGIN_STAMP, services::nowNs() + 5'000'000'000));
  EXPECT_TRUE(script.bothAdvance("feedforward_rejected.start_time", start, 1));
  script.feedforward(profile(4, FfC::TIME_ORIGIN_EPISODE_START, services::nowNs() - 5'000'000'000));
  EXPECT_TRUE(script.bothAdvance("feedforward_rejected.start_time", start, 2))
      << "window already over";

  auto torque = script.counts("feedforward_rejected.torque");
  p = profile(5, FfC::TIME_ORIGIN_STAMP, services::nowNs());
  p.weights({1e4, 1e4, 1e4, 1e4});  // far beyond either plant's torque bound
  script.feedforward(p);
  EXPECT_TRUE(script.bothAdvance("feedforward_rejected.torque", torque, 1));

  auto accepted = script.counts("feedforward_accepted");
  script.feedforward(profile(6, FfC::TIME_ORIGIN_STAMP, services::nowNs() - 20'000'000));
  EXPECT_TRUE(script.bothAdvance("feedforward_accepted", accepted, 1))
      << "a valid profile stamped 20 ms ago: started by both";

  // A touchdown never comes (standing robot / no estimator input): both expire it.
  auto expired = script.counts("feedforward_rejected.expired");
  script.feedforward(profile(7, FfC::TIME_ORIGIN_NEXT_TOUCHDOWN, services::nowNs()));
  EXPECT_TRUE(script.bothAdvance("feedforward_rejected.expired", expired, 1));
  EXPECT_EQ(script.count("sim", "feedforward_accepted"), accepted.at("sim") + 1);
  EXPECT_EQ(script.count("hw_bridge", "feedforward_accepted"), accepted.at("hw_bridge") + 1);

  // 4. Commands stop: the watchdog sends both to damping.
  auto trips = script.counts("watchdog_trips");
  script.streamCommands(false);
  EXPECT_TRUE(waitFor(
      [&] {
        return script.mode("sim") == "damping" && script.mode("hw_bridge") == "damping" &&
               script.count("sim", "watchdog_trips") > trips.at("sim") &&
               script.count("hw_bridge", "watchdog_trips") > trips.at("hw_bridge");
      },
      10s))
      << "sim " << script.mode("sim") << ", bridge " << script.mode("hw_bridge");

  // 5. Running again, then the e-stop: both switch to damping (e-stop) and hold it while
  // commands keep coming.
  script.streamCommands(true);
  ASSERT_TRUE(waitFor(
      [&] { return script.mode("sim") == "running" && script.mode("hw_bridge") == "running"; },
      20s));
  script.estop(true);
  EXPECT_TRUE(waitFor(
      [&] { return script.mode("sim") == "estop" && script.mode("hw_bridge") == "estop"; }, 10s))
      << "sim " << script.mode("sim") << ", bridge " << script.mode("hw_bridge");
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(script.mode("sim"), "estop");
  EXPECT_EQ(script.mode("hw_bridge"), "estop");
  EXPECT_EQ(script.value("sim", "estop"), "1");
  EXPECT_EQ(script.value("hw_bridge", "estop"), "1");
  EXPECT_GE(script.count("sim", "estop_events"), 1);
  EXPECT_GE(script.count("hw_bridge", "estop_events"), 1);
  script.streamCommands(false);
  script.estop(false);
  sim_node.shutdown();
  bridge.shutdown();
}

TEST(PlantContract, SimLifecycleInactiveHoldsCommandsUntilActivated) {
  Script script;
  sim::SimPlantOptions so;
  so.watchdog_s = kWatchdog_s;
  so.estop_wait_s = 10.0;
  sim::SimPlantNode sim_node(
      sim::loadSimConfig(std::string(PRONK_SOURCE_DIR) + "/sim/config/default.yaml"), so);
  EXPECT_EQ(sim_node.state(), services::LifecycleState::kUnconfigured);
  ASSERT_TRUE(sim_node.configure());
  ASSERT_TRUE(waitFor([&] { return script.value("sim", "lifecycle") == "inactive"; }, 20s));
  script.streamCommands(true);
  ASSERT_TRUE(waitFor([&] { return script.count("sim", "commands_accepted") > 10; }, 20s));
  EXPECT_EQ(script.mode("sim"), "standby") << "inactive: commands received, not executed";
  ASSERT_TRUE(sim_node.activate());
  EXPECT_TRUE(waitFor([&] { return script.mode("sim") == "running"; }, 10s));
  ASSERT_TRUE(sim_node.deactivate());
  EXPECT_TRUE(waitFor([&] { return script.mode("sim") == "damping"; }, 10s))
      << "deactivated while running: damping, as the bridge's orderly disable";
  script.streamCommands(false);
  ASSERT_TRUE(sim_node.cleanup());
  EXPECT_EQ(sim_node.state(), services::LifecycleState::kUnconfigured);
}

}  // namespace
