// Run-time registry of every pronk message type (generated from the .msg/.srv files):
// ROS and DDS type names, a TopicDataType factory, a CDR -> YAML printer and the
// ros2msg definition text. Used by generic tools (pronk topic echo, the recorder).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace pronk::msgs {

struct TypeInfo {
  std::string ros_name;    //!< "pronk_msgs/msg/JointState" (services: "pkg/srv/Name_Request")
  std::string dds_name;    //!< "pronk_msgs::msg::dds_::JointState_"
  std::string definition;  //!< .msg text + dependencies, rosbag2/MCAP "ros2msg" encoding
  //! New TopicDataType (caller owns it, e.g. wrap in eprosima::fastdds::dds::TypeSupport).
  std::function<eprosima::fastdds::dds::TopicDataType*()> create_type_support;
  //! Deserializes a CDR payload INCLUDING its 4-byte encapsulation header and prints it as
  //! YAML (one `field: value` line per member, nested messages indented by 2).
  //! Throws std::runtime_error on truncated or malformed data.
  std::function<void(const unsigned char* data, std::size_t size, std::ostream& os)> print_yaml;
  //! Serialized (CDR with header) deterministic test sample: every field set to a distinct
  //! value derived from `seed`, sequences of length 1..3. For tests and demos.
  std::function<std::vector<uint8_t>(uint64_t seed)> make_sample;
};

/// Every generated type (messages, service requests and responses).
const std::vector<TypeInfo>& allTypes();

/// Lookup by DDS name ("pkg::msg::dds_::Name_") or ROS name ("pkg/msg/Name"); nullptr if unknown.
const TypeInfo* findType(const std::string& dds_or_ros_name);

/// "pkg/msg/Name" -> "pkg::msg::dds_::Name_"; throws std::invalid_argument on a malformed name.
std::string rosToDdsTypeName(const std::string& ros_name);
/// "pkg::msg::dds_::Name_" -> "pkg/msg/Name"; returns the input unchanged when it is not of that
/// form.
std::string ddsToRosTypeName(const std::string& dds_name);

}  // namespace pronk::msgs
