#include "pronk/services/params.hpp"

#include <cstdio>
#include <cstdlib>

#include "pronk/common/archive_yaml.hpp"
#include "pronk/common/config.hpp"
#include "pronk/services/ros_args.hpp"

namespace pronk::services {

YAML::Node loadNodeParameters(const std::string& path, const std::string& node_name) {
  const YAML::Node root = cfg::loadYamlFile(path);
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

namespace {

void flatten(const YAML::Node& n, const std::string& path, std::vector<std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      flatten(kv.second, path.empty() ? k : path + "." + k, out);
    }
    return;
  }
  YAML::Emitter e;
  e << YAML::Flow << n;
  out.push_back(path + "=" + (n.IsNull() ? std::string() : std::string(e.c_str())));
}

}  // namespace

std::vector<std::string> nodeParameterAssignments(const std::string& file,
                                                  const std::string& node_name) {
  std::vector<std::string> out;
  if (!file.empty()) flatten(loadNodeParameters(file, node_name), "", out);
  for (const auto& [name, value] : globalRosArgs().params) out.push_back(name + "=" + value);
  return out;
}

namespace detail {

std::set<std::string> topKeys(const std::vector<cfg::Leaf>& leaves) {
  std::set<std::string> out;
  for (const cfg::Leaf& l : leaves) out.insert(l.path.substr(0, l.path.find_first_of(".[")));
  return out;
}

std::string topKey(const std::string& assignment) {
  return assignment.substr(0, assignment.find_first_of(".[="));
}

}  // namespace detail

std::string paramsFileFromEnvironment() {
  const char* f = std::getenv("PRONK_PARAMS_FILE");
  return f == nullptr ? std::string() : std::string(f);
}

void rejectNodeParameters(const std::string& file, const std::string& node_name) {
  if (!globalRosArgs().params.empty()) {
    throw ConfigError("-p " + globalRosArgs().params.front().first + ": node " + node_name +
                      " has no parameters");
  }
  if (file.empty()) return;
  const YAML::Node p = loadNodeParameters(file, node_name);
  if (p.size() > 0) {
    throw ConfigError(file + ": node " + node_name + " has no parameters, but the file sets " +
                      p.begin()->first.as<std::string>() + " for it");
  }
}

bool acceptsNoParameters(const std::string& program, const std::string& node_name) {
  try {
    rejectNodeParameters(paramsFileFromEnvironment(), remappedNodeName(globalRosArgs(), node_name));
    return true;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", program.c_str(), e.what());
    return false;
  }
}

}  // namespace pronk::services
