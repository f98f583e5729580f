// ROS 2's standard robot topics beside pronk's own, published by both plant nodes
// (pronk-sim-node realtime, pronk-hw-bridge), so rviz2, robot_state_publisher, PlotJuggler and
// Foxglove work without a pronk type:
//   /joint_states       sensor_msgs/msg/JointState: the 12 URDF joint names (FR_hip_joint, ...),
//                       position / velocity / effort, header.stamp = the plant stamp   Default
//   /tf                 tf2_msgs/msg/TFMessage: odom -> trunk from the base state        Default
//   /tf_static          tf2_msgs/msg/TFMessage: the URDF's fixed joints (imu, feet)      Latched
//   /robot_description  std_msgs/msg/String: the URDF text                               Latched
//   /diagnostics        diagnostic_msgs/msg/DiagnosticArray: one status per
//                       /pronk/diagnostics sample (name "pronk/<component>")            Default
// Reliable writers (Default / Latched): robot_state_publisher and tf2 read reliably, and
// best-effort readers (PlotJuggler's sensor-data profile) match a reliable writer as well.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "pronk/common/plant.hpp"
#include "pronk/services/node.hpp"

namespace pronk_msgs::msg {
class Diagnostics;
}

namespace pronk::services {

namespace ros_topic {
inline constexpr char kJointStates[] = "/joint_states";
inline constexpr char kTf[] = "/tf";
inline constexpr char kTfStatic[] = "/tf_static";
inline constexpr char kRobotDescription[] = "/robot_description";
inline constexpr char kDiagnostics[] = "/diagnostics";
}  // namespace ros_topic

struct RosTopicsOptions {
  std::string urdf_file;  ///< empty = defaultUrdfFile()
  std::string odom_frame = "odom";
  std::string base_frame = "trunk";  ///< the URDF's root link
};

/// The E-Go URDF of this source tree (sim/models/ego.urdf).
std::string defaultUrdfFile();
/// URDF joint names in pronk's joint order: jointNames()[j] + "_joint".
const std::array<std::string, kNumJoints>& urdfJointNames();

class RosTopics {
 public:
  /// Reads and parses the URDF (std::invalid_argument naming the file when missing or invalid,
  /// or when it lacks one of the 12 joints), creates the writers, latches /robot_description
  /// and /tf_static.
  RosTopics(const Node& node, const RosTopicsOptions& options = {});
  ~RosTopics();

  void publishJointState(const PlantJointState& s, std::int64_t stamp_ns);
  void publishBase(const PlantBaseState& s, std::int64_t stamp_ns);
  void publishDiagnostics(const pronk_msgs::msg::Diagnostics& d);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pronk::services
