// ROS_AUTOMATIC_DISCOVERY_RANGE (ROS 2 Iron+), honoured by Context beside ROS_LOCALHOST_ONLY.
#pragma once

#include <optional>
#include <string>

namespace pronk::services {

enum class DiscoveryRange {
  kSubnet,     //!< SUBNET / SYSTEM_DEFAULT: Fast DDS defaults (multicast discovery on the LAN)
  kLocalhost,  //!< LOCALHOST: pronk's loopback-only transports (applyLocalhostOnly)
  kOff,        //!< OFF: no other participant is discovered (rmw_fastrtps: 1 participant max)
};

/// Parses a ROS_AUTOMATIC_DISCOVERY_RANGE value (LOCALHOST, SUBNET, OFF, SYSTEM_DEFAULT; empty =
/// unset -> nullopt). Throws std::invalid_argument naming the variable otherwise.
std::optional<DiscoveryRange> parseDiscoveryRange(const std::string& value);

/// The range a Context uses when ContextOptions::localhost_only is unset:
/// PRONK_LOCALHOST_ONLY=1 -> LOCALHOST (pronk's safety switch wins); else
/// ROS_AUTOMATIC_DISCOVERY_RANGE when set; else ROS_LOCALHOST_ONLY=1 -> LOCALHOST; else SUBNET.
DiscoveryRange discoveryRangeFromEnvironment();

}  // namespace pronk::services
