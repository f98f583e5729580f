// The recorder and the replayer talk DDS through pronk::services's generic (serialized) pub/sub
// and graph (services/, docs/runtime.md "Generic"). This header converts between the runtime's
// QoS and the rmw profiles stored in a bag, and between ROS and DDS names as rosbag2 stores them.
#pragma once

#include <cstdint>
#include <string>

#include "pronk/bag/qos.hpp"
#include "pronk/services/qos.hpp"

namespace pronk::bag {

/// The profile rosbag2 stores for a discovered publisher: history UNKNOWN, depth 0 (not
/// announced), reliability, durability, deadline, lifespan and liveliness as announced.
QosProfile offeredProfile(const services::Qos& announced);

/// Runtime QoS with the profile's reliability, durability, deadline, lifespan and liveliness and
/// a keep-last history of `depth` (>= 1).
services::Qos toRuntimeQos(const QosProfile& profile, int32_t depth);

/// "/a/b" (or "a/b") -> "rt/a/b", without further validation (any recorded name replays).
std::string rosTopicToDds(const std::string& ros_topic);
/// "rt/a/b" -> "/a/b"; "" for DDS topics that are not ROS topics (services, ros_discovery_info).
std::string ddsTopicToRos(const std::string& dds_topic);
/// "pkg/msg/Name" -> "pkg::msg::dds_::Name_"; other names are returned unchanged.
std::string rosTypeToDds(const std::string& ros_type);

}  // namespace pronk::bag
