// Plain data types shared by the rosbag2 writer and reader.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pronk/bag/qos.hpp"

namespace pronk::bag {

/// One row of the `topics` table.
struct TopicInfo {
  std::string name;  ///< ROS name, e.g. "/joint_states"
  std::string type;  ///< ROS type, e.g. "pronk_msgs/msg/JointState"
  std::string serialization_format = "cdr";
  std::vector<QosProfile> offered_qos;  ///< stored as the Humble YAML string
};

/// One recorded message: the rmw-serialized CDR bytes, including the 4-byte
/// encapsulation header (00 01 00 00 for CDR little endian).
struct BagMessage {
  std::string topic;
  int64_t timestamp_ns = 0;  ///< receive time, ns since the Unix epoch
  std::vector<uint8_t> data;
};

struct TopicSummary {
  TopicInfo topic;
  uint64_t message_count = 0;
};

/// What `pronk bag info` prints (computed from the database, not metadata.yaml,
/// so that it is right for a bag whose writer crashed).
struct BagSummary {
  std::vector<std::string> files;  ///< relative to the bag directory
  uint64_t size_bytes = 0;         ///< sum of the .db3 (+ -wal) sizes
  std::string storage_identifier = "sqlite3";
  int schema_version = 0;  ///< 0 when the db has no `schema` table
  std::string ros_distro;
  int64_t starting_time_ns = 0;
  int64_t duration_ns = 0;
  uint64_t message_count = 0;
  std::vector<TopicSummary> topics;  ///< in `topics.id` order
  bool has_metadata_yaml = false;
};

/// Human-readable summary in the layout of `ros2 bag info`.
std::string formatSummary(const BagSummary& s);

}  // namespace pronk::bag
