// pronk-learner's command line (CLI11 through pronk/common/cli.hpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace pronk::learner {

struct LearnerArgs {
  std::string plan, out, config, sim_config, reference = "/pronk/reference";
  /// --set filc.key=value / sim.key=value, after the node's ROS parameters (same key paths).
  std::vector<std::string> sets;
  std::vector<std::string> workers{"auto"};
  double discover_s = 2.0;
  int iterations = 150;  ///< 150 episodic, 110 continuous unless --iterations is given
  double call_timeout_s = 30.0;
  double wait_s = 60.0;
  int in_flight = 2;
  bool continuous = false;
  std::string h_in, weights_in;
  double settle_s = 1.5, stand_timeout_s = 60.0, stream_timeout_s = 5.0, command_rate_hz = 100.0;
};

/// Parses argv (ROS arguments already removed) into *out and fills the mode's defaults
/// (iterations, config). Returns the exit code for main() (0 after --help, 2 on bad input, with
/// the message on stderr), or nullopt to run.
std::optional<int> parseLearnerArgs(int argc, char** argv, LearnerArgs* out);

}  // namespace pronk::learner
