// Learning loops on top of FilcProblem / FilcUpdater and the plant interfaces:
// episodic (reset every iteration, Sec. VI-A/B) and continuous (no reset,
// Sec. VI-C). No I/O besides the per-iteration callback.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pronk/learner/continuous_limits.hpp"
#include "pronk/learner/filc.hpp"
#include "pronk/learner/plant.hpp"

namespace pronk::learner {

struct IterationRecord {
  int iteration = 0;          ///< 0 = first run (alpha_0)
  double mae = 0.0;           ///< Eq. 29, unweighted
  double weighted_mae = 0.0;  ///< mean |W E| (continuous: x excluded by s_x = 0)
  double cot = 0.0;
  double energy_J = 0.0;
  double distance_m = 0.0;  ///< episodic: per episode; continuous: cumulative
  double wall_s = 0.0;      ///< since the start of the run (H identification included)
  double stride_time_s = 0.0;
  int clamped = 0;
  bool plant_ok = true;
  std::string plant_status;
  SagittalState end_state{};
  /// Continuous, with ContinuousOptions::actuator_limit_Nm: max_t |u_i| of the feedforward this
  /// stride ran with, and how many weights the actuator-limit projection changed after it.
  SagittalLimits ff_peak_Nm{};
  int ff_projected = 0;
  /// Continuous: the raw error Ybar - Y of this stride (m o, instance-major; empty after a fall).
  Eigen::VectorXd error;
  std::vector<std::pair<std::string, double>> energy_audit;  ///< PlantResult::energy_audit
};

struct EpisodicOptions {
  int iterations = 150;  ///< number of plant runs (the last one is evaluated, not updated)
  std::optional<Eigen::VectorXd> initial_weights;
  bool record_final_trajectory = true;
  /// Extension (not in the thesis): re-identify H around the current weights
  /// every this many iterations (0 = never, thesis); costs m o + 1 episodes each.
  int reidentify_every = 0;
  /// Iterations whose trajectory is kept (Fig. 7 top panel).
  std::vector<int> record_iterations;
  std::function<void(const IterationRecord&)> on_iteration;
  /// Called with "iterations" before the first iteration and after every re-identification,
  /// "H re-identification" before one, "final run" before the best-weights run after a stop
  /// (MeteredEpisodicPlant::setPhase books the episodes per phase).
  std::function<void(const std::string& phase)> on_phase;
  /// An iteration at exactly the weights of an identification's d episode uses that episode's
  /// result (the plant is deterministic) instead of running it again. false: always run.
  bool reuse_identification_episode = true;
};

struct EpisodicOutcome {
  LearnStatus status = LearnStatus::kCompleted;
  std::vector<IterationRecord> history;
  Eigen::VectorXd final_weights;  ///< weights of the last run (best weights if stopped)
  Eigen::VectorXd best_weights;
  double best_mae = 0.0;
  ConvergenceReport convergence;
  PlantResult final_run;  ///< run with final_weights (trajectory if requested)
  std::vector<std::pair<int, PlantResult>> recorded;  ///< record_iterations that ran
  std::int64_t clamp_count = 0;
  double wall_s = 0.0;
  int reidentifications = 0;
  /// Iterations whose weights were exactly those of an identification's d episode: its
  /// result was used instead of running the episode again (LiftedModel::d_run).
  int reused_episodes = 0;
};

/// Runs `iterations` episodes, updating the weights after each one with the
/// gain built from `model` (Q = q I, S = s I of the problem's config).
/// `wall_offset_s` is added to every wall_s (e.g. H identification time).
EpisodicOutcome runEpisodic(const FilcProblem& problem, const LiftedModel& model,
                            EpisodicPlant& plant, const EpisodicOptions& options,
                            double wall_offset_s = 0.0);

/// Open-loop baseline: the plan torques without learning, one episode.
/// The baseline keeps simulating after a fall so every output exists.
PlantResult runOpenLoop(const FilcProblem& problem, EpisodicPlant& plant, bool record_trajectory);

struct ContinuousOptions {
  int iterations = 110;
  std::optional<Eigen::VectorXd> initial_weights;
  bool from_standstill = true;  ///< else start at the plan's initial apex state
  /// Start from this complete plant state instead (overrides from_standstill), e.g. the
  /// final state of a previous cycle (ContinuousPlant::resetToFullState must support it).
  std::optional<std::vector<double>> initial_full_state;
  double max_stride_factor = 1.5;  ///< stride ends at the latest at factor x planned stride time
  bool record_trajectory = true;   ///< CoM path over all strides
  /// The plant's sagittal actuator limits (sagittalTorqueLimits of its joint limits): reported
  /// per stride (IterationRecord::ff_peak_Nm) and, with the config's limit_feedforward, the
  /// learned weights are projected so the feedforward stays within them (FeedforwardLimiter).
  std::optional<SagittalLimits> actuator_limit_Nm;
  std::function<void(const IterationRecord&)> on_iteration;
};

struct ContinuousOutcome {
  LearnStatus status = LearnStatus::kCompleted;
  std::vector<IterationRecord> history;
  Eigen::VectorXd final_weights;
  Eigen::VectorXd best_weights;
  ConvergenceReport convergence;
  double distance_m = 0.0;  ///< x(end) - x(start)
  int falls = 0;
  std::int64_t clamp_count = 0;
  std::vector<double> t_s;  ///< CoM path (plant time)
  std::vector<SagittalState> x;
  double wall_s = 0.0;
  std::vector<double> final_full_state;  ///< plant state at the end (if the plant reports it)
};

/// Continuous learning (Eq. 28): each stride starts where the previous one
/// ended; outputs are taken relative to the stride's start x; the final-apex
/// instance (node N) is the stride-end state. A fall ends the run.
ContinuousOutcome runContinuous(const FilcProblem& problem, const LiftedModel& model,
                                ContinuousPlant& plant, const ContinuousOptions& options);

}  // namespace pronk::learner
