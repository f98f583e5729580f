// Node parameters from a ROS-style YAML file:
//   sim:                 # node name (or "/**" for every node)
//     ros__parameters:
//       rate_hz: 1000.0
// Read the returned node strictly through a field list: cfg::readYaml
// (pronk/common/archive_yaml.hpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "pronk/common/archive_yaml.hpp"

namespace pronk::services {

/// Returns the `ros__parameters` mapping for `node_name` (merged over "/**" if both exist).
/// Throws pronk::ConfigError naming the file and key on: unreadable/invalid YAML, a non-mapping
/// top level, a node section with keys other than `ros__parameters`. Sections of other nodes are
/// ignored. Returns an empty map when the file has no section for this node.
YAML::Node loadNodeParameters(const std::string& path, const std::string& node_name);

/// The parameters of `node_name` as config key assignments "a.b.c=value" (ROS parameter name =
/// the config's key path with dots; nested mappings are joined with dots, lists are values),
/// from `file`'s section (skipped when `file` is empty) followed by the `-p name:=value` ROS
/// arguments of the process. Apply them with pronk::cfg::applyOverrides: every name and value
/// is then checked by the config's field list.
std::vector<std::string> nodeParameterAssignments(const std::string& file,
                                                  const std::string& node_name);

/// A config with a field list as the parameters file of one node,
///   NODE: {ros__parameters: {<obj's keys>}}
/// e.g. cfg::printResolved(ParametersFile<NodeParams>{"planner", p}, comment) prints what
/// loadNodeParameters reads back (a node's --print-config).
template <class T>
struct ParametersFile {
  std::string node_name;
  T params;
  template <class A>
  void serialize(A& a) {
    a.group(node_name.c_str(),
            [&](auto& n) { n.group("ros__parameters", [&](auto& r) { params.serialize(r); }); });
  }
};

namespace detail {
/// The first key of every leaf of a field list ("contact" of "contact.friction_mu").
std::set<std::string> topKeys(const std::vector<cfg::Leaf>& leaves);
/// The first key of an assignment "a.b[i]=value".
std::string topKey(const std::string& assignment);
}  // namespace detail

/// A node's runtime options (its flags: rate, priority, ...) as parameters beside its config:
/// the assignments (nodeParameterAssignments) whose first key is a key of `options`' field list
/// are applied to `options` strictly (range and type; pronk::ConfigError naming the key); the
/// others are returned for the config. The option keys must not be keys of `config` too
/// (std::logic_error). Flags win over parameters: parse the command line again afterwards
/// (pronk::cli::reparse).
template <class Options, class Config>
std::vector<std::string> applyNodeOptions(Options& options, const Config& config,
                                          const std::vector<std::string>& assignments) {
  const std::set<std::string> option_keys = detail::topKeys(cfg::keyList(options));
  for (const std::string& k : detail::topKeys(cfg::keyList(config))) {
    if (option_keys.count(k))
      throw std::logic_error("node option '" + k + "' is also a key of the node's config");
  }
  std::vector<std::string> mine, rest;
  for (const std::string& a : assignments)
    (option_keys.count(detail::topKey(a)) ? mine : rest).push_back(a);
  cfg::applyOverrides(options, mine);
  return rest;
}

/// PRONK_PARAMS_FILE (set by `--ros-args --params-file F` and by `pronk launch`), or "".
std::string paramsFileFromEnvironment();

/// For programs without parameters: throws pronk::ConfigError when `file` has parameters for
/// `node_name` (or "/**") or a `-p` ROS argument was given, so that nothing given is ignored.
void rejectNodeParameters(const std::string& file, const std::string& node_name);

/// rejectNodeParameters(paramsFileFromEnvironment(), `node_name` after a __node:= remap) for the
/// main() of a program without parameters, right after initCommandLine: prints
/// "<program>: error: <reason>" and returns false (the caller exits 2) when one was given.
bool acceptsNoParameters(const std::string& program, const std::string& node_name);

}  // namespace pronk::services
