// pronk-learn's application object: fILC against the in-process pronk::sim plant, episodic or
// continuous, writing the run's files through the shared writers (pronk/learner/run_output.hpp).
#pragma once

#include <string>

#include "pronk/common/plan.hpp"
#include "pronk/learner/config.hpp"
#include "pronk/sim/episode.hpp"

namespace pronk::learner {

/// pronk-learn's command line (flag names and defaults: learn_app.cpp, addFlags()).
struct LearnArgs {
  std::string plan, out, config, sim_config, h_in, weights_in, state_in, terrain = "flat";
  std::vector<std::string> sets;  ///< --set filc.key=value / sim.key=value (the plant config)
  int iterations = -1;            ///< -1: 150 episodic, 110 continuous
  int workers = 0;                ///< 0: one per hardware thread
  int reidentify = 0;
  unsigned seed = 1;
  double amplitude = 0.02;
  bool continuous = false, replace_nominal = false, plots = true, quiet = false, from_apex = false;
};

/// Resolved inputs of a run: plan, learner config, plant config (outputs at the config's point).
/// Throws (std::exception) on a missing file or a bad config: the caller exits 2.
class LearnApp {
 public:
  explicit LearnApp(LearnArgs args);
  /// Exit code: 0 success, 1 learning / plant failure. Throws std::invalid_argument on bad
  /// input found while running (exit 2).
  int run();

 private:
  int episodic();
  int continuous();
  void plots(const std::string& mode) const;

  LearnArgs a_;
  Plan plan_;
  learner::FilcConfig cfg_;
  sim::SimConfig sim_cfg_;
};

}  // namespace pronk::learner
