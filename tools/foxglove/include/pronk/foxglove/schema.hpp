// Channel schemas: the `ros2msg` message definition text of a ROS type, as foxglove_bridge and
// rosbag2 send it (root .msg verbatim, then each dependency once after an 80 x '=' line and
// "MSG: pkg/Type"). pronk's types come from the generated message registry (built from idl/).
#pragma once

#include <string>

namespace pronk::foxglove {

struct Schema {
  std::string name;      //!< "pronk_msgs/msg/JointState"
  std::string encoding;  //!< "ros2msg", or "" when the type is unknown
  std::string text;      //!< full definition, "" when unknown
};

/// Schema for a ROS type name ("pkg/msg/Name") or DDS type name ("pkg::msg::dds_::Name_").
/// Unknown types (not generated in this build) give an empty text and encoding, as the ROS 2
/// bridge does when a definition is missing: the channel is still advertised.
Schema schemaFor(const std::string& ros_or_dds_type);

}  // namespace pronk::foxglove
