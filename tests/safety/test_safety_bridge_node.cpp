// The bridge node (virtual backend, in process) started into an already-engaged, latched e-stop
// while a controller streams commands (learner/launch/continuous_hw.yaml does --autostart
// activate): activation must be refused and not one frame may reach a motor, i.e. no
// enter-motor-mode frame and no command frame outside DISABLED (the disabled poll of all-zero
// frames to read states is the only traffic). Released, the same node activates. Runs inside
// its own network namespace.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "hw_bridge_node.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/testing/wait_for.hpp"

using namespace std::chrono_literals;
using namespace pronk;

namespace {

using pronk::testing::waitFor;

std::string relaxedConfig() {
  YAML::Node cfg = YAML::LoadFile(std::string(PRONK_HW_CONFIG_DIR) + "/vcan_4bus.yaml");
  cfg["loop"]["reply_timeout_s"] = 0.3;  // loaded CI machine
  cfg["loop"]["rate_Hz"] = 500;
  cfg["safety"]["estop_wait_s"] = 5.0;  // discovery in a loaded namespace
  const std::string path = ::testing::TempDir() + "/safety_bridge_node.yaml";
  std::ofstream f(path);
  f << cfg;
  return path;
}

}  // namespace

TEST(SafetyBridgeNode, LatchedEstopRefusesActivationAndNoFrameReachesAMotor) {
  services::Node operator_node("safety_operator");
  auto estop_pub = operator_node.createPublisher<pronk_msgs::msg::EStop>("/pronk/estop",
                                                                         services::Qos::Latched());
  pronk_msgs::msg::EStop e;
  e.stamp(services::now());
  e.engaged(true);
  e.source("operator");
  e.reason("test: engaged before the bridge starts");
  estop_pub->publish(e);  // latched: the bridge's reader gets it on discovery

  // A controller streaming hold commands at 200 Hz the whole time.
  auto cmd_pub = operator_node.createPublisher<pronk_msgs::msg::JointCommand>(
      "/pronk/joint_command", services::Qos::Default());
  std::atomic<bool> stop{false};
  std::thread controller([&] {
    pronk_msgs::msg::JointCommand c;
    c.mode(pronk_msgs::msg::JointCommand_Constants::MODE_PD);
    for (int j = 0; j < kNumJoints; ++j) {
      const int k = j % kJointsPerLeg;
      c.q_ref()[j] = k == kThigh ? kRestThighRad : k == kCalf ? kRestCalfRad : 0.0;
      c.kp()[j] = 20.0;
      c.kd()[j] = 0.5;
    }
    uint64_t seq = 0;
    while (!stop) {
      c.seq(++seq);
      c.stamp(services::now());
      cmd_pub->publish(c);
      std::this_thread::sleep_for(5ms);
    }
  });

  hw_bridge::HwBridgeNodeOptions o;
  o.calibration_file = relaxedConfig();
  o.backend = "virtual";
  hw_bridge::HwBridgeNode node(o);
  ASSERT_TRUE(node.configure());
  ASSERT_NE(node.bridge(), nullptr);
  EXPECT_FALSE(node.activate());  // refused: the latched e-stop arrived within estop_wait_s
  // Give a wrongly started bridge every chance to show it: 0.5 s more of streamed commands.
  std::this_thread::sleep_for(500ms);
  hw_bridge::Diagnostics d;
  node.bridge()->snapshot(nullptr, &d);
  EXPECT_EQ(d.mode, hw_bridge::BridgeMode::kDisabled);
  EXPECT_EQ(d.motor_mode_requests, 0u);
  EXPECT_EQ(d.enabled_command_frames, 0u);
  EXPECT_TRUE(d.estop);
  EXPECT_GT(d.ticks, 100u);  // the loop was running all along

  // Released: the same node activates and the motors are enabled.
  e.engaged(false);
  e.stamp(services::now());
  estop_pub->publish(e);
  ASSERT_TRUE(waitFor(
      [&] {
        node.bridge()->snapshot(nullptr, &d);
        return !d.estop;
      },
      5000ms));
  EXPECT_TRUE(node.activate());
  node.bridge()->snapshot(nullptr, &d);
  EXPECT_GT(d.motor_mode_requests, 0u);
  stop = true;
  controller.join();
  EXPECT_TRUE(node.shutdown());
}

TEST(SafetyBridgeNode, AnyEngagedSourceHoldsTheEstop) {
  services::Node a("estop_a"), b("estop_b");
  auto pa = a.createPublisher<pronk_msgs::msg::EStop>("/pronk/estop", services::Qos::Latched());
  auto pb = b.createPublisher<pronk_msgs::msg::EStop>("/pronk/estop", services::Qos::Latched());
  hw_bridge::HwBridgeNodeOptions o;
  o.calibration_file = relaxedConfig();
  o.backend = "virtual";
  hw_bridge::HwBridgeNode node(o);
  ASSERT_TRUE(node.configure());
  ASSERT_TRUE(pa->waitForSubscriptions(1, 10s));
  ASSERT_TRUE(pb->waitForSubscriptions(1, 10s));
  pronk_msgs::msg::EStop e;
  e.engaged(true);
  e.source("pendant");
  pa->publish(e);
  hw_bridge::Diagnostics d;
  ASSERT_TRUE(waitFor(
      [&] {
        node.bridge()->snapshot(nullptr, &d);
        return d.estop;
      },
      5000ms));
  // Another operator's release does not release the pendant's stop.
  e.engaged(false);
  e.source("dashboard");
  pb->publish(e);
  std::this_thread::sleep_for(300ms);
  node.bridge()->snapshot(nullptr, &d);
  EXPECT_TRUE(d.estop);
  e.source("pendant");
  pa->publish(e);
  EXPECT_TRUE(waitFor(
      [&] {
        node.bridge()->snapshot(nullptr, &d);
        return !d.estop;
      },
      5000ms));
  EXPECT_TRUE(node.shutdown());
}
