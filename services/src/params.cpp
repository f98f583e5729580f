#include "pronk/runtime/params.hpp"

#include "pronk/common/config.hpp"

namespace pronk::rt {

YAML::Node loadNodeParameters(const std::string& path, const std::string& node_name) {
  const YAML::Node root = StrictMap::LoadFile(path);
  YAML::Node result(YAML::NodeType::Map);
  if (root.IsNull()) return result;
  if (!root.IsMap()) throw ConfigError(path + ": top level must be a mapping of node names");
  auto merge = [&](const std::string& key) {
    const YAML::Node section = root[key];
    if (!section.IsMap())
      throw ConfigError(path + ": " + key + ": must be a mapping with ros__parameters");
    for (const auto& kv : section) {
      const std::string k = kv.first.as<std::string>();
      if (k != "ros__parameters") {
        throw ConfigError(path + ": " + key + "." + k + ": unknown key (expected ros__parameters)");
      }
    }
    const YAML::Node params = section["ros__parameters"];
    if (params.IsNull()) return;
    if (!params.IsMap())
      throw ConfigError(path + ": " + key + ".ros__parameters: must be a mapping");
    for (const auto& kv : params) result[kv.first.as<std::string>()] = kv.second;
  };
  // Sections of other nodes are allowed (one file may configure several nodes).
  if (root["/**"]) merge("/**");
  if (root[node_name]) merge(node_name);
  if (root["/" + node_name]) merge("/" + node_name);
  return result;
}

}  // namespace pronk::rt
