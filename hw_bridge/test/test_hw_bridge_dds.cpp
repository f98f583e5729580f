// pronk-hw-bridge node over DDS (run inside its own network namespace):
// lifecycle, joint_states / joint_command / feedforward / estop / diagnostics,
// base-state passthrough, with the virtual-bus + emulator backend.
#include <gtest/gtest.h>
#include <net/if.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "hw_bridge_node.hpp"
#include "pronk/hw_bridge/socketcan.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/testing/wait_for.hpp"

using namespace std::chrono_literals;
using namespace pronk;

namespace {

double rest(int j) {
  const int k = j % kJointsPerLeg;
  return k == kThigh ? kRestThighRad : k == kCalf ? kRestCalfRad : 0.0;
}

struct Observed {
  std::mutex mu;
  pronk_msgs::msg::JointState js;
  uint64_t js_count = 0;
  std::map<std::string, std::string> diag;
  uint8_t diag_level = 255;
  uint64_t base_count = 0;
  std::string get(const std::string& k) {
    std::lock_guard<std::mutex> lk(mu);
    auto it = diag.find(k);
    return it == diag.end() ? "" : it->second;
  }
};

using pronk::testing::waitFor;

}  // namespace

TEST(HwBridgeDds, LifecycleTopicsWatchdogEstop) {
  // Shipped VM calibration with timeouts relaxed for a loaded CI machine.
  YAML::Node cfg = YAML::LoadFile(std::string(PRONK_HW_CONFIG_DIR) + "/vcan_4bus.yaml");
  cfg["loop"]["reply_timeout_s"] = 0.3;
  cfg["loop"]["watchdog_timeout_s"] = 0.1;
  cfg["loop"]["ramp_s"] = 0.1;
  cfg["loop"]["rate_Hz"] = 500;
  const std::string path = ::testing::TempDir() + "/hw_bridge_dds_test.yaml";
  {
    std::ofstream f(path);
    f << cfg;
  }
  hw_bridge::HwBridgeNodeOptions o;
  o.calibration_file = path;
  o.backend = "virtual";
  o.diagnostics_rate_Hz = 20;
  o.base_state_input = "/pronk/estimator/base_state";
  hw_bridge::HwBridgeNode node(o);

  services::Node client("learner_stub");
  Observed obs;
  auto js_sub = client.createSubscription<pronk_msgs::msg::JointState>(
      "/pronk/joint_states", services::Qos::SensorData(),
      [&](const pronk_msgs::msg::JointState& m) {
        std::lock_guard<std::mutex> lk(obs.mu);
        obs.js = m;
        ++obs.js_count;
      });
  auto diag_sub = client.createSubscription<pronk_msgs::msg::Diagnostics>(
      "/pronk/diagnostics", services::Qos::Default(), [&](const pronk_msgs::msg::Diagnostics& m) {
        std::lock_guard<std::mutex> lk(obs.mu);
        obs.diag.clear();
        for (const auto& v : m.values()) obs.diag[v.key()] = v.value();
        obs.diag_level = m.level();
      });
  auto base_sub = client.createSubscription<pronk_msgs::msg::BaseState>(
      "/pronk/base_state", services::Qos::SensorData(), [&](const pronk_msgs::msg::BaseState&) {
        std::lock_guard<std::mutex> lk(obs.mu);
        ++obs.base_count;
      });
  auto cmd_pub = client.createPublisher<pronk_msgs::msg::JointCommand>("/pronk/joint_command",
                                                                       services::Qos::Default());
  auto ff_pub = client.createPublisher<pronk_msgs::msg::FeedforwardProfile>(
      "/pronk/feedforward", services::Qos::Latched());
  auto estop_pub =
      client.createPublisher<pronk_msgs::msg::EStop>("/pronk/estop", services::Qos::Latched());
  auto est_pub = client.createPublisher<pronk_msgs::msg::BaseState>("/pronk/estimator/base_state",
                                                                    services::Qos::SensorData());

  ASSERT_TRUE(node.configure());
  ASSERT_TRUE(node.activate());
  ASSERT_TRUE(cmd_pub->waitForSubscriptions(1, 5s));
  ASSERT_TRUE(waitFor([&] { return obs.get("mode") == "damping"; }, 5000ms)) << obs.get("mode");
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(obs.mu);
        return obs.js_count > 10 && std::abs(obs.js.position()[1] - rest(1)) < 0.01 &&
               (obs.js.status()[1] & pronk_msgs::msg::JointState_Constants::STATUS_DISABLED) == 0;
      },
      3000ms));

  // Commands at 200 Hz: thigh target rest + 0.1 with kp 20, plus Eq. 30 (60 around rest).
  pronk_msgs::msg::JointCommand cmd;
  cmd.mode(pronk_msgs::msg::JointCommand_Constants::MODE_PD);
  for (int j = 0; j < kNumJoints; ++j) {
    cmd.q_ref()[j] = rest(j) + (j % kJointsPerLeg == kThigh ? 0.1 : 0.0);
    cmd.kp()[j] = 20.0;
    cmd.kd()[j] = 0.5;
  }
  for (int i = 0; i < 300; ++i) {
    cmd.seq(uint64_t(i));
    cmd.stamp(services::now());
    cmd_pub->publish(cmd);
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_EQ(obs.get("mode"), "running");
  {
    std::lock_guard<std::mutex> lk(obs.mu);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const int j = jointIndex(leg, kThigh);
      EXPECT_NEAR(obs.js.position()[j], rest(j) + 20.0 * 0.1 / 80.0, 0.006) << j;
    }
  }
  // NaN command rejected at the boundary.
  cmd.q_ref()[4] = std::nan("");
  cmd_pub->publish(cmd);
  EXPECT_TRUE(waitFor([&] { return obs.get("commands_rejected") == "1"; }, 2000ms));

  // Feedforward (time origin = stamp) is accepted and executed locally.
  pronk_msgs::msg::FeedforwardProfile ff;
  ff.stamp(services::now());
  ff.profile_id(7);
  ff.time_origin(pronk_msgs::msg::FeedforwardProfile_Constants::TIME_ORIGIN_STAMP);
  ff.variance_s2(4e-4);
  ff.nominal_dt_s(0.01);
  ff.nominal_torque(std::vector<double>(4 * 30, 1.0));
  ff_pub->publish(ff);
  EXPECT_TRUE(waitFor([&] { return obs.get("feedforward_accepted") == "1"; }, 2000ms));

  // Base state from the external estimator is passed through.
  pronk_msgs::msg::BaseState bs;
  for (int i = 0; i < 20; ++i) {
    bs.stamp(services::now());
    est_pub->publish(bs);
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(obs.mu);
        return obs.base_count > 5;
      },
      2000ms));

  // Inputs stop -> watchdog -> damping.
  EXPECT_TRUE(waitFor(
      [&] { return obs.get("mode") == "damping" && obs.get("watchdog_trips") != "0"; }, 3000ms))
      << obs.get("mode");

  // E-stop latches a fault.
  pronk_msgs::msg::EStop e;
  e.engaged(true);
  e.source("test");
  estop_pub->publish(e);
  EXPECT_TRUE(waitFor([&] { return obs.get("mode") == "fault"; }, 2000ms));
  EXPECT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(obs.mu);
        return obs.diag_level == pronk_msgs::msg::Diagnostics_Constants::LEVEL_ERROR;
      },
      2000ms));
  e.engaged(false);
  estop_pub->publish(e);

  // Orderly disable through the lifecycle.
  EXPECT_TRUE(node.deactivate());
  EXPECT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(obs.mu);
        return obs.diag["mode"] == "disabled" &&
               (obs.js.status()[0] & pronk_msgs::msg::JointState_Constants::STATUS_DISABLED) != 0;
      },
      2000ms));
  EXPECT_TRUE(node.cleanup());
  EXPECT_TRUE(node.shutdown());
}

TEST(HwBridgeDds, ConfigureFailsCleanlyOnBadCalibration) {
  hw_bridge::HwBridgeNodeOptions o;
  o.calibration_file = "/nonexistent/calib.yaml";
  o.backend = "virtual";
  hw_bridge::HwBridgeNode node(o, "hw_bridge_bad");
  EXPECT_FALSE(node.configure());
  EXPECT_EQ(node.state(), services::LifecycleState::kUnconfigured);
  // SocketCAN on this kernel (no AF_CAN) or missing interfaces: configure fails, no crash.
  hw_bridge::HwBridgeNodeOptions s;
  s.calibration_file = std::string(PRONK_HW_CONFIG_DIR) + "/vcan_4bus.yaml";
  s.backend = "socketcan";
  hw_bridge::HwBridgeNode node2(s, "hw_bridge_can");
  if (!hw_bridge::SocketCanTransport::kernelSupportsCan() || if_nametoindex("vcan0") == 0) {
    EXPECT_FALSE(node2.configure());
  }
}

#ifdef PRONK_HW_HAVE_SIM
TEST(HwBridgeDds, SimBackendStandsAndPublishesBaseState) {
  YAML::Node cfg = YAML::LoadFile(std::string(PRONK_HW_CONFIG_DIR) + "/vcan_4bus.yaml");
  cfg["loop"]["reply_timeout_s"] = 0.3;
  cfg["loop"]["rate_Hz"] = 500;
  cfg["loop"]["ramp_s"] = 0.1;
  cfg["safety"]["estop_wait_s"] = 0.0;  // no e-stop publisher here: enable at once, robot standing
  const std::string path = ::testing::TempDir() + "/hw_bridge_dds_sim.yaml";
  {
    std::ofstream f(path);
    f << cfg;
  }
  hw_bridge::HwBridgeNodeOptions o;
  o.calibration_file = path;
  o.backend = "sim";
  hw_bridge::HwBridgeNode node(o, "hw_bridge_sim");
  services::Node client("learner_stub_sim");
  std::mutex mu;
  pronk_msgs::msg::BaseState base;
  uint64_t n_base = 0;
  auto base_sub = client.createSubscription<pronk_msgs::msg::BaseState>(
      "/pronk/base_state", services::Qos::SensorData(), [&](const pronk_msgs::msg::BaseState& m) {
        std::lock_guard<std::mutex> lk(mu);
        base = m;
        ++n_base;
      });
  auto cmd_pub = client.createPublisher<pronk_msgs::msg::JointCommand>("/pronk/joint_command",
                                                                       services::Qos::Default());
  ASSERT_TRUE(node.configure());
  ASSERT_TRUE(node.activate());
  ASSERT_TRUE(cmd_pub->waitForSubscriptions(1, 5s));
  pronk_msgs::msg::JointCommand cmd;
  cmd.mode(pronk_msgs::msg::JointCommand_Constants::MODE_PD);
  for (int j = 0; j < kNumJoints; ++j) {
    cmd.q_ref()[j] = rest(j);
    cmd.kp()[j] = j % kJointsPerLeg == kHip ? 20.0 : 0.0;  // Eq. 30 holds thigh and calf
    cmd.kd()[j] = 0.3;
  }
  for (int i = 0; i < 200; ++i) {
    cmd.stamp(services::now());
    cmd_pub->publish(cmd);
    std::this_thread::sleep_for(5ms);
  }
  {
    std::lock_guard<std::mutex> lk(mu);
    EXPECT_GT(n_base, 20u);
    EXPECT_GT(base.position()[2], 0.2);  // trunk height: standing on the simulated ground
    EXPECT_LT(base.position()[2], 0.34);
    for (int k = 0; k < kNumLegs; ++k) EXPECT_TRUE(base.foot_contact()[k]) << k;
  }
  EXPECT_TRUE(node.deactivate());
  EXPECT_TRUE(node.shutdown());
}
#endif
