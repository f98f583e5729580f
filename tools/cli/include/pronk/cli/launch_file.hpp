// Launch files of `pronk launch`: the ROS 2 YAML launch format (the subset below, so one file
// runs under `pronk launch` and `ros2 launch`) and pronk's older `processes:` schema.
//
// ROS 2 format (launch_yaml):
//   launch:
//   - arg: {name: rtf, default: "1.0", description: "..."}     # value: include arg / name:=value
//   - let: {name: out, value: "$(var base)/out"}
//   - set_env: {name: PRONK_LOCALHOST_ONLY, value: "1"}
//   - node:                       # pkg, exec required; exec looked up next to pronk-launch, PATH
//       pkg: pronk
//       exec: pronk-sim-node
//       name: sim                 # -> --ros-args -r __node:=sim (and the [sim] output prefix)
//       namespace: /pronk         # -> -r __ns:=/pronk
//       args: "realtime --rtf $(var rtf)"
//       param: [{name: rate_hz, value: 500}, {from: "$(dirname)/sim.yaml"}]  # -> --params-file
//       remap: [{from: /pronk/joint_states, to: /robot/joint_states}]     # -> -r from:=to
//       env: [{name: X, value: Y}]
//       on_exit: shutdown         # when it exits, stop everything (else the launch goes on)
//       sigterm_timeout: "10"     # SIGTERM -> SIGKILL delay at the stop (longest wins; 5 s)
//       if: $(var with_sim)       # / unless: skip the entity unless true / when true
//   - executable: {cmd: "bash $(dirname)/x.sh", name: x, cwd: /tmp, args: "...", env: [...]}
//   - include: {file: "$(dirname)/other.launch.yaml", arg: [{name: rtf, value: "0.5"}]}
//   - group: {scoped: true, children: [...]}   # arg/let/set_env inside stay inside
// Substitutions in every string: $(var NAME), $(env NAME [DEFAULT]), $(dirname) (folder of the
// file being read), $(find-pkg-share pronk) (pronk's data folder: see data_dir.hpp), nestable.
// `output`, `launch-prefix`-free: output always goes to the terminal prefixed with [name].
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pronk::cli::launch {

struct ProcessSpec {
  std::string name;        //!< output prefix, unique
  std::string executable;  //!< resolved absolute path
  std::vector<std::string> args;
  std::vector<std::pair<std::string, std::string>> env;
  std::string cwd;         //!< empty = inherit
  std::string parameters;  //!< old schema: exported as PRONK_PARAMS_FILE (absolute) or empty
  bool required = true;    //!< when it exits, everything stops
};

struct ArgSpec {
  std::string name, default_value, description;
  bool has_default = false;
};

struct LaunchSpec {
  double grace_period_s = 5.0;
  std::vector<ProcessSpec> processes;
  std::vector<ArgSpec> args;  //!< declared arguments (top file and includes)
  //! Inline `param` values written as ROS 2 parameter files: path -> YAML text. The caller
  //! writes them before starting the processes (their paths are already in `args`).
  std::vector<std::pair<std::string, std::string>> param_files;
};

struct LaunchError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Parses a launch file of either format. `cli_args` are the `name:=value` of the command line
/// (ROS 2 format only); `temp_dir` is where inline parameter files will be written;
/// `exe_dir` is searched for executables before PATH. `args_only` (--show-args): collect the
/// declared arguments only (missing values allowed, no process resolved). Throws LaunchError
/// naming the file and key.
LaunchSpec parseLaunchFile(const std::string& path,
                           const std::map<std::string, std::string>& cli_args,
                           const std::string& temp_dir, const std::string& exe_dir,
                           bool args_only = false);

/// Evaluates the substitutions of `text` (exposed for tests). `vars` are the launch arguments.
std::string substitute(const std::string& text, const std::map<std::string, std::string>& vars,
                       const std::string& dirname);

/// Splits a command line like a POSIX shell (quotes, backslash) without expanding anything.
std::vector<std::string> splitCommandLine(const std::string& s);

}  // namespace pronk::cli::launch
