// LearnerNode: the DDS node of pronk-learner (docs/learner.md, "DDS process"). Episodic mode
// learns on the sim's episode services (DdsEpisodicPlant, learner_node.cpp); continuous mode
// stride by stride through the streaming topics of a running plant (DdsContinuousPlant,
// learner_node_continuous.cpp). Both write their files through the writers pronk-learn uses
// (pronk/learner/run_output.hpp).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "learner_args.hpp"
#include "pronk/common/plan.hpp"
#include "pronk/learner/config.hpp"
#include "pronk/learner/filc.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/sim/episode.hpp"

namespace pronk::learner {

class LearnerNode {
 public:
  /// Creates the node "learner" and its publishers: /pronk/learning_status (every iteration),
  /// /pronk/feedforward (latched, the current profile), /pronk/stride_result.
  explicit LearnerNode(const LearnerArgs& args);

  /// The whole run. Exit codes: 0 completed or interrupted (SIGINT/SIGTERM, best weights kept),
  /// 1 learning stopped / plant failure / no worker, 2 bad reference. Throws ConfigError /
  /// std::invalid_argument on bad input (exit 2).
  int run();

 private:
  void status(std::uint8_t state, std::uint32_t iteration, double mae, double best, double cot,
              const std::vector<double>& weights, const std::string& message);
  void publishFeedforward(const FeedforwardProfile& p, std::uint64_t id);
  /// Every Episode service named /pronk/sim/episode* in the DDS graph (a server has a writer on
  /// "rr/<name>Reply"): waits up to --wait-s for the first, then --discover-s for more. Sorted.
  std::vector<std::string> discoverWorkers();
  /// --plan, else the latched reference topic (within --wait-s); nullopt if none came.
  std::optional<Plan> reference();
  /// Episodic fILC on the episode workers (DdsEpisodicPlant).
  int runEpisodicMode(const Plan& plan, const learner::FilcConfig& cfg,
                      const learner::FilcProblem& problem, const sim::SimConfig& sim_cfg);
  /// Continuous learning through the streaming topics (DdsContinuousPlant + runContinuous).
  int runContinuousMode(const Plan& plan, const learner::FilcConfig& cfg,
                        const learner::FilcProblem& problem, const sim::SimConfig& sim_cfg);
  /// Gives reliable readers a moment to receive the final samples.
  void letReadersCatchUp();

  LearnerArgs a_;
  services::Node node_;
  std::shared_ptr<services::Publisher<pronk_msgs::msg::LearningStatus>> status_pub_;
  std::shared_ptr<services::Publisher<pronk_msgs::msg::FeedforwardProfile>> ff_pub_;
  std::shared_ptr<services::Publisher<pronk_msgs::msg::StrideResult>> stride_pub_;
};

/// LearningStatus state of a finished run: CONVERGED (completed), FAILED (plant failure),
/// STOPPED (diverged / NaN stop, or interrupted by a signal).
std::uint8_t finalLearningState(learner::LearnStatus status, bool interrupted);

}  // namespace pronk::learner
