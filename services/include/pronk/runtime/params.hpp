// Node parameters from a ROS-style YAML file:
//   sim:                 # node name (or "/**" for every node)
//     ros__parameters:
//       rate_hz: 1000.0
// Read the returned node with pronk::StrictMap (common/config.hpp) and call finish().
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace pronk::rt {

/// Returns the `ros__parameters` mapping for `node_name` (merged over "/**" if both exist).
/// Throws pronk::ConfigError naming the file and key on: unreadable/invalid YAML, a non-mapping
/// top level, a node section with keys other than `ros__parameters`. Sections of other nodes are
/// ignored. Returns an empty map when the file has no section for this node.
YAML::Node loadNodeParameters(const std::string& path, const std::string& node_name);

}  // namespace pronk::rt
