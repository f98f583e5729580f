// ROS 2 command-line arguments (`--ros-args ... [--]`, rcl's syntax) and name remapping, for
// every pronk executable (docs/runtime.md "Command line: --ros-args"):
//   pronk-sim-node --config sim.yaml --ros-args -r __ns:=/robot2 -r __node:=plant
//       -r joint_states:=/joint_states_raw --params-file sim.params.yaml   (one line)
// `init(argc, argv)` at the top of main() takes the ROS arguments out of argv (the program's own
// parser then sees only its own) and makes them the process-wide rules every Node applies.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pronk::services {

/// One remap rule `[node:]from:=to`. `node` empty = every node of the process.
struct RemapRule {
  std::string node;
  std::string from;
  std::string to;
};

struct RosArgs {
  std::vector<RemapRule> remaps;          //!< -r / --remap from:=to (topics and services)
  std::vector<RemapRule> namespaces;      //!< -r [node:]__ns:=/x (to = namespace)
  std::vector<RemapRule> node_names;      //!< -r [node:]__node:=y (or __name)
  std::vector<std::string> params_files;  //!< --params-file F (in order)
  std::vector<std::pair<std::string, std::string>> params;  //!< -p / --param name:=value
  std::optional<std::string> log_level;  //!< --log-level LEVEL (debug|info|warn|error|fatal)
  std::optional<std::string> enclave;    //!< -e / --enclave /x
  bool empty() const {
    return remaps.empty() && namespaces.empty() && node_names.empty() && params_files.empty() &&
           params.empty() && !log_level && !enclave;
  }
};

/// Parses rcl-style arguments. Every `--ros-args` starts a ROS section that runs to the next
/// `--` (consumed) or the end; several sections are merged. Arguments outside the sections are
/// returned in `rest` in order (args[0], the program name, included). Throws
/// std::invalid_argument naming the argument on: an unknown ROS flag, a flag without its value,
/// a malformed rule (no ":=", empty side, invalid name / namespace / node name).
RosArgs parseRosArgs(const std::vector<std::string>& args, std::vector<std::string>* rest);

/// The node's name and namespace after the `__node` / `__ns` rules (last matching rule wins;
/// node-specific `name:__ns:=` rules match the node's original name).
std::string remappedNodeName(const RosArgs& a, const std::string& node_name);
std::string remappedNamespace(const RosArgs& a, const std::string& node_name,
                              const std::string& node_namespace);

/// rcl's topic/service remapping: `fq_name` (already resolved against the node) is replaced by
/// the `to` of the first rule whose `from`, expanded against the same node, equals it; `to` is
/// expanded against the node too. Rules of other nodes are skipped. No match: fq_name.
std::string remapName(const RosArgs& a, const std::string& fq_name, const std::string& node_name,
                      const std::string& node_namespace);

/// Namespace of nodes created without NodeOptions::namespace_ in programs that call init()
/// (before `__ns`): "/pronk".
inline constexpr const char* kDefaultNamespace = "/pronk";

/// Parses the ROS arguments of argv, removes them from argv (argc updated; argv[argc] stays
/// nullptr) and installs them process-wide: every Node created afterwards applies `__node`,
/// `__ns` and the remap rules; nodes without an explicit namespace get `default_namespace`.
/// `--params-file F` sets PRONK_PARAMS_FILE (absolute path) for programs that read ROS
/// parameters; `--log-level` sets PRONK_LOG_LEVEL. Throws std::invalid_argument like
/// parseRosArgs; callers report it and exit 2.
void init(int& argc, char** argv, const std::string& default_namespace = kDefaultNamespace);

/// init() for a program's main(): on a bad ROS argument prints "<program>: <reason>" to stderr
/// and returns false (the caller exits 2). Usage, first thing in main():
///   if (!pronk::services::initCommandLine(argc, argv, "pronk-sim")) return 2;
bool initCommandLine(int& argc, char** argv, const char* program,
                     const std::string& default_namespace = kDefaultNamespace);

/// The process-wide arguments installed by init() (empty before).
const RosArgs& globalRosArgs();
/// The namespace for nodes without an explicit one: init()'s default_namespace, else "/".
std::string processDefaultNamespace();
/// Installs `a` process-wide without touching argv (tests, embedding).
void setGlobalRosArgs(const RosArgs& a, const std::string& default_namespace);

}  // namespace pronk::services
