// ROS 2's standard robot topics from both plant nodes (pronk/services/ros_topics.hpp), read back
// with the vendored ROS types by an ordinary participant inside a private network namespace:
// /joint_states (12 URDF joint names, the plant's values and stamps), /tf (odom -> trunk from the
// base state), /tf_static and /robot_description latched (received by a late joiner),
// /diagnostics as a DiagnosticArray.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "hw_bridge_node.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/services/ros_topics.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/services/topics.hpp"
#include "pronk/testing/wait_for.hpp"
#include "sim_plant_node.hpp"

using namespace std::chrono_literals;
using namespace pronk;

namespace {

using pronk::testing::waitFor;

/// Everything a ROS 2 tool would read, plus pronk's own streams for comparison.
class Reader {
 public:
  Reader() : node_("ros_topics_reader") {
    // Best-effort readers (PlotJuggler / sensor-data profile) must match the reliable writers.
    js_ = node_.createSubscription<sensor_msgs::msg::JointState>(
        services::ros_topic::kJointStates, services::Qos::SensorData(),
        [this](const sensor_msgs::msg::JointState& m) {
          std::lock_guard<std::mutex> lk(mu_);
          ros_js_[services::toNs(m.header().stamp())] = m;
          last_js_ = m;
        });
    pjs_ = node_.createSubscription<pronk_msgs::msg::JointState>(
        services::topic::kJointStates, services::topic::sensorData(),
        [this](const pronk_msgs::msg::JointState& m) {
          std::lock_guard<std::mutex> lk(mu_);
          pronk_js_[services::toNs(m.stamp())] = m;
        });
    tf_ = node_.createSubscription<tf2_msgs::msg::TFMessage>(
        services::ros_topic::kTf, services::Qos::Default(),
        [this](const tf2_msgs::msg::TFMessage& m) {
          std::lock_guard<std::mutex> lk(mu_);
          if (m.transforms().empty()) return;
          tf_by_stamp_[services::toNs(m.transforms()[0].header().stamp())] = m.transforms()[0];
          last_tf_ = m.transforms()[0];
        });
    bs_ = node_.createSubscription<pronk_msgs::msg::BaseState>(
        services::topic::kBaseState, services::topic::sensorData(),
        [this](const pronk_msgs::msg::BaseState& m) {
          std::lock_guard<std::mutex> lk(mu_);
          base_[services::toNs(m.stamp())] = m;
        });
    diag_ = node_.createSubscription<diagnostic_msgs::msg::DiagnosticArray>(
        services::ros_topic::kDiagnostics, services::Qos::Default(),
        [this](const diagnostic_msgs::msg::DiagnosticArray& m) {
          std::lock_guard<std::mutex> lk(mu_);
          for (const auto& s : m.status()) diag_status_[s.name()] = s;
        });
  }

  std::mutex mu_;
  std::map<std::int64_t, sensor_msgs::msg::JointState> ros_js_;
  std::map<std::int64_t, pronk_msgs::msg::JointState> pronk_js_;
  std::map<std::int64_t, geometry_msgs::msg::TransformStamped> tf_by_stamp_;
  std::map<std::int64_t, pronk_msgs::msg::BaseState> base_;
  std::map<std::string, diagnostic_msgs::msg::DiagnosticStatus> diag_status_;
  std::optional<sensor_msgs::msg::JointState> last_js_;
  std::optional<geometry_msgs::msg::TransformStamped> last_tf_;

 private:
  services::Node node_;
  std::shared_ptr<services::Subscription<sensor_msgs::msg::JointState>> js_;
  std::shared_ptr<services::Subscription<pronk_msgs::msg::JointState>> pjs_;
  std::shared_ptr<services::Subscription<tf2_msgs::msg::TFMessage>> tf_;
  std::shared_ptr<services::Subscription<pronk_msgs::msg::BaseState>> bs_;
  std::shared_ptr<services::Subscription<diagnostic_msgs::msg::DiagnosticArray>> diag_;
};

/// A participant that joins after the plant has published its latched topics.
void expectLatchedDescription() {
  services::Node late("ros_topics_late_joiner");
  std::mutex mu;
  std::string urdf;
  std::vector<geometry_msgs::msg::TransformStamped> statics;
  auto d = late.createSubscription<std_msgs::msg::String>(services::ros_topic::kRobotDescription,
                                                          services::Qos::Latched(),
                                                          [&](const std_msgs::msg::String& m) {
                                                            std::lock_guard<std::mutex> lk(mu);
                                                            urdf = m.data();
                                                          });
  auto s = late.createSubscription<tf2_msgs::msg::TFMessage>(
      services::ros_topic::kTfStatic, services::Qos::Latched(),
      [&](const tf2_msgs::msg::TFMessage& m) {
        std::lock_guard<std::mutex> lk(mu);
        statics = m.transforms();
      });
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(mu);
        return !urdf.empty() && !statics.empty();
      },
      20s))
      << "late joiner got no /robot_description or /tf_static";
  std::lock_guard<std::mutex> lk(mu);
  std::ifstream in(std::string(PRONK_SOURCE_DIR) + "/sim/models/ego.urdf");
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(urdf, file);
  // The URDF's fixed joints: the IMU on the trunk and a foot 0.213 m below each calf.
  bool imu = false, fr_foot = false;
  for (const auto& t : statics) {
    if (t.header().frame_id() == "trunk" && t.child_frame_id() == "imu_link") imu = true;
    if (t.header().frame_id() == "FR_calf" && t.child_frame_id() == "FR_foot") {
      fr_foot = true;
      EXPECT_NEAR(t.transform().translation().z(), -0.213, 1e-12);
      EXPECT_NEAR(t.transform().rotation().w(), 1.0, 1e-12);
    }
  }
  EXPECT_TRUE(imu);
  EXPECT_TRUE(fr_foot);
  EXPECT_EQ(statics.size(), 5u);  // imu + 4 feet
}

void expectUrdfNames(const sensor_msgs::msg::JointState& m) {
  ASSERT_EQ(m.name().size(), 12u);
  EXPECT_EQ(m.name()[0], "FR_hip_joint");
  EXPECT_EQ(m.name()[4], "FL_thigh_joint");
  EXPECT_EQ(m.name()[11], "RL_calf_joint");
  EXPECT_EQ(m.position().size(), 12u);
  EXPECT_EQ(m.velocity().size(), 12u);
  EXPECT_EQ(m.effort().size(), 12u);
}

TEST(RosTopics, SimNodePublishesTheStandardTopics) {
  Reader r;
  sim::SimPlantOptions so;
  so.estop_wait_s = 0.0;
  sim::SimPlantNode plant(
      sim::loadSimConfig(std::string(PRONK_SOURCE_DIR) + "/sim/config/default.yaml"), so);
  ASSERT_TRUE(plant.configure());
  ASSERT_TRUE(plant.activate());
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(r.mu_);
        return r.ros_js_.size() > 50 && r.tf_by_stamp_.size() > 50 &&
               r.diag_status_.count("pronk/sim");
      },
      20s));
  {
    std::lock_guard<std::mutex> lk(r.mu_);
    expectUrdfNames(*r.last_js_);
    // Same sample as /pronk/joint_states: matched by stamp, values equal.
    int matched = 0;
    for (const auto& [stamp, m] : r.ros_js_) {
      auto it = r.pronk_js_.find(stamp);
      if (it == r.pronk_js_.end()) continue;
      ++matched;
      for (int j = 0; j < 12; ++j) {
        EXPECT_EQ(m.position()[j], it->second.position()[j]);
        EXPECT_EQ(m.velocity()[j], it->second.velocity()[j]);
        EXPECT_EQ(m.effort()[j], it->second.effort()[j]);
      }
    }
    EXPECT_GT(matched, 10);
    // Standing robot: the thighs near the spring rest angle, the trunk about 0.3 m up.
    EXPECT_NEAR(r.last_js_->position()[1], kRestThighRad, 0.3);
    int tf_matched = 0;
    for (const auto& [stamp, t] : r.tf_by_stamp_) {
      EXPECT_EQ(t.header().frame_id(), "odom");
      EXPECT_EQ(t.child_frame_id(), "trunk");
      auto it = r.base_.find(stamp);
      if (it == r.base_.end()) continue;
      ++tf_matched;
      EXPECT_EQ(t.transform().translation().z(), it->second.position()[2]);
      EXPECT_EQ(t.transform().rotation().w(), it->second.orientation()[3]);
    }
    EXPECT_GT(tf_matched, 10);
    EXPECT_NEAR(r.last_tf_->transform().translation().z(), 0.3, 0.1);
    const auto& st = r.diag_status_["pronk/sim"];
    EXPECT_EQ(st.hardware_id(), "sim");
    bool mode = false;
    for (const auto& kv : st.values()) mode = mode || kv.key() == "mode";
    EXPECT_TRUE(mode);
  }
  std::this_thread::sleep_for(500ms);
  expectLatchedDescription();
  plant.shutdown();
}

TEST(RosTopics, BridgePublishesTheStandardTopics) {
  Reader r;
  services::Node op("ros_topics_operator");
  auto estop = op.createPublisher<pronk_msgs::msg::EStop>(services::topic::kEstop,
                                                          services::topic::latched());
  pronk_msgs::msg::EStop e;
  e.source("ros_topics_test");
  e.engaged(false);
  estop->publish(e);
  auto est = op.createPublisher<pronk_msgs::msg::BaseState>(services::topic::kEstimatorBaseState,
                                                            services::topic::sensorData());
  hw_bridge::HwBridgeNodeOptions bo;
  bo.calibration_file = std::string(PRONK_SOURCE_DIR) + "/hw_bridge/config/vcan_4bus.yaml";
  bo.backend = "virtual";
  hw_bridge::HwBridgeNode bridge(bo);
  ASSERT_TRUE(bridge.configure());
  ASSERT_TRUE(bridge.activate());
  // An estimator's base state: the bridge republishes it and puts odom -> trunk on /tf.
  pronk_msgs::msg::BaseState b;
  b.position({1.0, -2.0, 0.31});
  b.orientation({0.0, 0.0, std::sqrt(0.5), std::sqrt(0.5)});  // yawed 90 deg
  ASSERT_TRUE(waitFor(
      [&] {
        b.stamp(services::now());
        est->publish(b);
        std::lock_guard<std::mutex> lk(r.mu_);
        return r.ros_js_.size() > 50 && r.last_tf_ && r.diag_status_.count("pronk/hw_bridge");
      },
      20s));
  {
    std::lock_guard<std::mutex> lk(r.mu_);
    expectUrdfNames(*r.last_js_);
    int matched = 0;
    for (const auto& [stamp, m] : r.ros_js_) {
      auto it = r.pronk_js_.find(stamp);
      if (it == r.pronk_js_.end()) continue;
      ++matched;
      for (int j = 0; j < 12; ++j) EXPECT_EQ(m.position()[j], it->second.position()[j]);
    }
    EXPECT_GT(matched, 10);
    const auto& t = *r.last_tf_;
    EXPECT_EQ(t.header().frame_id(), "odom");
    EXPECT_EQ(t.child_frame_id(), "trunk");
    EXPECT_EQ(t.transform().translation().x(), 1.0);
    EXPECT_EQ(t.transform().translation().y(), -2.0);
    EXPECT_EQ(t.transform().translation().z(), 0.31);
    EXPECT_EQ(t.transform().rotation().z(), std::sqrt(0.5));
    EXPECT_EQ(t.transform().rotation().w(), std::sqrt(0.5));
    const auto& st = r.diag_status_["pronk/hw_bridge"];
    EXPECT_LE(st.level(), 2);
    EXPECT_FALSE(st.values().empty());
  }
  expectLatchedDescription();
  bridge.shutdown();
}

}  // namespace
