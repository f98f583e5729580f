// YAML -> CDR for any registered message type, driven by the type's ros2msg definition text
// (pronk::msgs::TypeInfo::definition), as `ros2 topic pub` / `ros2 service call` fill a message
// from YAML. Used by `pronk topic pub`, `pronk service call`, `pronk estop`.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pronk/msgs/type_registry.hpp"

namespace YAML {
class Node;
}

namespace pronk::cli {

/// Finds a type by "pkg/msg/Name", "pkg/Name" or its DDS name; throws std::invalid_argument
/// naming the type (and listing the known ones) when it is not registered.
const msgs::TypeInfo& findTypeOrThrow(const std::string& name);

/// Serializes `value` (a YAML mapping; null or an empty string = all defaults) as a `info` message:
/// CDR little endian INCLUDING the 4-byte encapsulation header (what GenericPublisher takes).
/// Missing fields take the definition's default value, else zero / empty; fixed arrays must
/// have their exact length. A builtin_interfaces/Time field given as `now` is the current
/// CLOCK_REALTIME. Throws std::invalid_argument naming the field path on an unknown field,
/// wrong kind, out-of-range integer or wrong array length.
std::vector<uint8_t> yamlToCdr(const msgs::TypeInfo& info, const YAML::Node& value);
std::vector<uint8_t> yamlToCdr(const msgs::TypeInfo& info, const std::string& yaml_text);

}  // namespace pronk::cli
