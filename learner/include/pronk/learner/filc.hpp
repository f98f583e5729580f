// Functional iterative learning control (thesis Sec. VI, Eq. 14-29).
//
//   u_j(t) = u_nominal(t) + pi(t) alpha_j           (Eq. 16, 26-27)
//   Y_j    = d + H alpha_j                          (Eq. 19)
//   L      = (H^T Q H + S)^-1 H^T Q                 (Eq. 25)
//   alpha_{j+1} = alpha_j + L W (Ybar - Y_j)        (Eq. 20, 28; W = I episodic)
//   MAE    = sum_i |Ybar_i - Y_j,i| / (m o)         (Eq. 29)
//
// Dimensions: m = 6 sagittal outputs [x, z, pitch, xd, zd, pitch_rate],
// o time instances, n_columns = m o basis columns (H square). Y is stacked
// instance-major: Y[6 k + s] = state s at instance k.
#pragma once

#include <Eigen/Dense>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pronk/common/feedforward.hpp"
#include "pronk/common/plan.hpp"
#include "pronk/learner/plant.hpp"

namespace pronk::learner {

constexpr int kNumOutputs = kNumSagittalStates;

/// Design parameters of the learning controller. Defaults = thesis episodic
/// tuning (Sec. VIII-B): Q = S = I, sigma^2 = 0.0004, instances {75, 100, 150}.
struct FilcConfig {
  std::vector<int> instance_nodes{75, 100, 150};  ///< plan node indices
  double variance_s2 = 4e-4;                      ///< Gaussian variance sigma^2
  double q = 1.0;                                 ///< Q = q I (error weight)
  double s = 1.0;                                 ///< S = s I (input-change weight)
  /// Extension (issue 13): R = input_weight G, a cost on the learned feedforward itself,
  /// input_weight x integral_stance |u_ff|^2 dt (G = basisGram, pronk/learner/input_cost.hpp),
  /// 1 / (N^2 m^2 s). 0 = thesis (no input cost, the same gain bit for bit). Episodic only.
  double input_weight = 0.0;
  /// What the input cost measures (config key input_cost): kTorque = integral |u_ff|^2 dt
  /// (R = r G); kPower = integral sum_i (u_ff,i thetadot_i)^2 dt along the plan's stance joint
  /// rates (R = r G_power, the squared power of the learned feedforward).
  enum class InputCost { kTorque, kPower };
  InputCost input_cost = InputCost::kTorque;
  /// Per-state error scaling s of W = diag(s, ..., s) (Eq. 28). Episodic: ones.
  std::array<double, kNumOutputs> w_scale{1, 1, 1, 1, 1, 1};
  /// Learned feedforward added on top of the plan torques (true, default) or
  /// replacing them (false).
  bool add_nominal = true;
  /// Excitation amplitude a of H identification, N m s (weight units; a
  /// normalised Gaussian of weight a has area a N m s, peak a/(sigma sqrt(2 pi))).
  double excitation_amplitude = 0.05;
  bool central_differences = false;  ///< identify with +-a (2 mo + 0 episodes) instead of d and +a
  double weight_bound = 20.0;        ///< |alpha_i| clamp, N m s
  int divergence_iterations = 8;     ///< stop when the error grew this many iterations in a row
  bool double_stride =
      false;  ///< App. B: reference repeated once, instances {50,100,150,225,250,300}

  // ---- Extensions (not in the thesis; the thesis-exact variant is model_update
  // kFixed, step_control kNone, output_point "trunk_origin" is the old plant point).
  /// How H evolves during learning: kFixed = identified once (thesis);
  /// kBroyden = rank-one secant ("good Broyden") update from every iteration's
  /// (delta alpha, delta Y), no extra episodes; L is recomputed from the new H.
  enum class ModelUpdate { kFixed, kBroyden };
  ModelUpdate model_update = ModelUpdate::kFixed;
  /// kNone = always apply alpha + L W E (thesis); kBacktrack = a trial whose error
  /// metric is not below the best so far is rejected: the weights return to the
  /// best ones and the step from there is scaled by step_shrink (grows back by
  /// 1/step_shrink, up to 1, after every accepted trial).
  enum class StepControl { kNone, kBacktrack };
  StepControl step_control = StepControl::kNone;
  double step_shrink = 0.5;  ///< in (0, 1)
  /// Point of the plant's sagittal state (the sim's outputs.point): "com" (whole-body
  /// centre of mass, what the reduced model's state means) or "trunk_origin".
  std::string output_point = "trunk_origin";
  /// Episodic: re-identify H around the current weights every this many iterations
  /// (0 = never). Added to EpisodicOptions::reidentify_every by the CLI.
  int reidentify_every = 0;
  /// Extension, with step_control kBacktrack: re-identify H around the BEST weights after
  /// this many consecutive rejected trials (0 = never); the step scale is reset to 1.
  int reidentify_after_rejections = 0;
  /// Continuous extension: keep the feedforward within the plant's actuator limits
  /// (FeedforwardLimiter). kProject: the weights are projected after every update so the
  /// smooth profile stays within the limits; kClip: the profile sent to the plant is saturated
  /// sample by sample (a ZOH profile on a 5x finer grid), as the motors would. Config key
  /// `feedforward_limit: none | project | clip` (absent = none, thesis).
  enum class FeedforwardLimit { kNone, kProject, kClip };
  FeedforwardLimit feedforward_limit = FeedforwardLimit::kNone;
  /// Continuous extension: forgetting factor lambda of alpha_{j+1} = (1 - lambda) alpha_j +
  /// L W E_j (leaky ILC): bounds the weights by |L W E| / lambda without a hard clamp (measured:
  /// fewer falls across plans, less learning; docs/learner.md). Config key `weight_leak` in
  /// [0, 1) (absent = 0, thesis).
  double weight_leak = 0.0;
  /// Continuous extension: touchdown-synchronised stance (StrideSpec::sync_touchdown).
  bool sync_touchdown = false;
  /// Extension (issue #21): flight posture. A leg whose foot is off the ground tracks the plan's
  /// touchdown joint angles with the plant's PD instead of the spring rest posture (the 2D plan's
  /// massless legs land at those angles); in stance the PD tracks the rest posture as before.
  /// kFlight: from every take-off to the touchdown; kDescent: from the stride start (the apex)
  /// to each leg's touchdown only (the leg swings after the apex, not while the feet are still
  /// near the ground). Config key `flight_posture: none | flight | descent` (absent = none).
  enum class FlightPosture { kNone, kFlight, kDescent };
  FlightPosture flight_posture = FlightPosture::kNone;
  /// Plant configuration this tuning belongs to (a sim YAML, relative paths are relative
  /// to the source tree); "" = the tool's default (sim/config/default.yaml). Used by
  /// pronk-learn when no --sim-config is given.
  std::string sim_config;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// The reference and basis derived from a plan and a config. Immutable.
class FilcProblem {
 public:
  FilcProblem(const Plan& plan, const FilcConfig& config);

  const Plan& plan() const { return plan_; }
  /// The flight posture (the plan's touchdown joint angles, [hind_thigh, hind_calf,
  /// front_thigh, front_calf] rad) when config().flight_posture is not kNone, else empty.
  const std::optional<SagittalInput>& flightPosture() const { return flight_q_; }
  bool flightPostureUntilTouchdown() const {
    return config_.flight_posture == FilcConfig::FlightPosture::kDescent;
  }
  const FilcConfig& config() const { return config_; }
  /// The reset-based episode of this problem with `profile`: initial state, output times,
  /// duration and flight posture (the one place an episode of the problem is described).
  EpisodeSpec episodeSpec(const FeedforwardProfile& profile, bool record_trajectory = false) const;
  int numInstances() const { return static_cast<int>(nodes_.size()); }
  int numOutputs() const { return kNumOutputs * numInstances(); }
  int numColumns() const { return numOutputs(); }
  const std::vector<int>& nodes() const { return nodes_; }
  const std::vector<double>& outputTimes() const { return times_; }
  /// Reference super-vector Ybar (m o).
  const Eigen::VectorXd& reference() const { return ybar_; }
  /// Reference states at every node of the (possibly doubled) stride, for plots.
  const std::vector<double>& referenceTimes() const { return ref_t_; }
  const std::vector<SagittalState>& referenceStates() const { return ref_x_; }
  /// Episode length (s) and initial state (plan apex).
  double duration() const { return ref_t_.back(); }
  const SagittalState& initialState() const { return ref_x_.front(); }
  /// Diagonal of the error scaling W (m o).
  Eigen::VectorXd wDiagonal() const;

  /// The feedforward profile for weights alpha (size numColumns()).
  FeedforwardProfile profile(const Eigen::VectorXd& alpha) const;
  /// The plan torques alone (open-loop baseline), independent of add_nominal.
  FeedforwardProfile openLoopProfile() const;
  /// Stacks outputs at the instances into Y (m o).
  Eigen::VectorXd stack(const std::vector<SagittalState>& outputs) const;

 private:
  Plan plan_;
  FilcConfig config_;
  std::optional<SagittalInput> flight_q_;
  std::vector<int> nodes_;
  std::vector<double> times_;
  std::vector<double> ref_t_;
  std::vector<SagittalState> ref_x_;
  Eigen::VectorXd ybar_;
  FeedforwardProfile base_;  // basis and nominal, zero weights
};

/// Mean absolute error of Eq. 29.
double meanAbsoluteError(const Eigen::VectorXd& error);

/// Lifted trial-domain model Y = d + H alpha with its provenance.
struct LiftedModel {
  Eigen::MatrixXd H;
  Eigen::VectorXd d;
  double excitation_amplitude = 0.0;
  double variance_s2 = 0.0;
  std::vector<int> instance_nodes;
  std::vector<double> output_times_s;
  double t_touchdown_s = 0.0;
  double t_takeoff_s = 0.0;
  std::string source;  ///< free text, e.g. "pronk-sim excitation, plan elastic"
  bool add_nominal = true;
  double identification_wall_s = 0.0;
  int episodes = 0;
  /// The episode that gave d, at the weights d_weights (in memory only, not in H.json): the
  /// plant is deterministic, so runEpisodic uses it for an iteration at exactly these weights
  /// instead of running the same episode again. Empty for a model loaded from a file.
  std::shared_ptr<const PlantResult> d_run;
  Eigen::VectorXd d_weights;

  /// Throws std::invalid_argument if H/d do not fit `problem` (dims, basis).
  void checkCompatible(const FilcProblem& problem) const;
};

/// Identifies H by excitation (Eq. 23): free response d (alpha = 0) plus one
/// episode per column with alpha = a e_i: H[:, i] = (Y_i - d) / a; or central
/// differences (Y(+a e_i) - Y(-a e_i)) / 2a. All episodes start at the plan's
/// initial state and are submitted as one batch. Throws std::runtime_error if
/// an excitation episode fails.
LiftedModel identifyLiftedModel(const FilcProblem& problem, EpisodicPlant& plant);
/// Same around the operating point alpha0 (d = Y(alpha0), columns from alpha0 + a e_i):
/// re-linearisation during learning.
LiftedModel identifyLiftedModel(const FilcProblem& problem, EpisodicPlant& plant,
                                const Eigen::VectorXd& alpha0);

void saveLiftedModel(const LiftedModel& model, const std::string& path);
LiftedModel loadLiftedModel(const std::string& path);

/// Good-Broyden rank-one secant update (extension): returns H + (dY - H da) da^T / (da^T da),
/// which satisfies H_new da = dY and leaves H unchanged on the orthogonal complement of
/// da (so n orthogonal steps on a linear plant reproduce its H exactly). da == 0 -> H.
Eigen::MatrixXd broydenUpdate(const Eigen::MatrixXd& H, const Eigen::VectorXd& da,
                              const Eigen::VectorXd& dY);

/// L = (H^T Q H + S)^-1 H^T Q with diagonal Q, S (Eq. 25).
Eigen::MatrixXd learningGain(const Eigen::MatrixXd& H, const Eigen::VectorXd& q_diag,
                             const Eigen::VectorXd& s_diag);

/// The gain of `problem`'s config (Q = q I, S = s I) for `model`, which must fit the problem
/// (LiftedModel::checkCompatible).
Eigen::MatrixXd learningGain(const FilcProblem& problem, const LiftedModel& model);

/// Convergence certificate of the weight iteration for the model H.
struct ConvergenceReport {
  double spectral_radius = 0.0;     ///< rho(I - L W H); < 1 <=> asymptotic convergence (Eq. 21)
  double max_singular_value = 0.0;  ///< ||I - L W H||_2; < 1 => monotonic convergence
  double h_condition = 0.0;         ///< cond(H) (2-norm)
  /// Zero entries of W leave this many directions of alpha uncorrected: their
  /// eigenvalues of I - L W H are exactly 1 (marginal, neither learning nor growing).
  int unlearned_directions = 0;
  /// Largest |eigenvalue| among the remaining (learned) directions.
  double learned_radius = 0.0;
  bool converges() const { return spectral_radius < 1.0 - 1e-12; }
  /// Convergent on the learned subspace (what continuous mode with s_x = 0 can offer).
  bool convergesOnLearnedSubspace() const { return learned_radius < 1.0 - 1e-12; }
};
/// For the continuous rule alpha += L W E the iteration matrix is I - L W H.
ConvergenceReport convergenceReport(const Eigen::MatrixXd& L, const Eigen::MatrixXd& H,
                                    const Eigen::VectorXd& w_diag);
/// With an input cost (input_cost.hpp) the iteration matrix is I - L W H - K.
ConvergenceReport convergenceReport(const Eigen::MatrixXd& L, const Eigen::MatrixXd& H,
                                    const Eigen::VectorXd& w_diag, const Eigen::MatrixXd& K);

/// Why learning stopped (or kRunning).
enum class LearnStatus { kRunning, kCompleted, kDiverged, kNaN, kPlantFailed };
std::string toString(LearnStatus s);

/// The update of Eq. 20/28 with safety: NaN and divergence stop, weight clamp,
/// best weights kept. Pure algebra, no plant.
class FilcUpdater {
 public:
  FilcUpdater(Eigen::MatrixXd L, Eigen::VectorXd reference, Eigen::VectorXd w_diag,
              double weight_bound, int divergence_iterations);

  void setWeights(const Eigen::VectorXd& alpha);
  /// Replaces the weights of the next trial (e.g. projected onto the actuator limits) without
  /// touching the best weights or the history.
  void setNextWeights(const Eigen::VectorXd& alpha);
  /// Replaces the gain (e.g. after re-identifying H); keeps weights and history.
  void setGain(const Eigen::MatrixXd& L);
  /// Extension: the input-cost matrix K of alpha += L W E - K alpha (input_cost.hpp); an
  /// all-zero K switches it off (the thesis update, unchanged arithmetic).
  void setInputCost(const Eigen::MatrixXd& K);
  const Eigen::VectorXd& weights() const { return alpha_; }
  const Eigen::VectorXd& bestWeights() const { return best_alpha_; }
  double bestError() const { return best_metric_; }
  double bestMae() const { return best_mae_; }
  LearnStatus status() const { return status_; }
  /// Total number of weight components clamped so far.
  std::int64_t clampCount() const { return clamp_count_; }

  struct Step {
    double mae = 0.0;     ///< Eq. 29 on the raw error
    double metric = 0.0;  ///< mean |W E|, used for divergence and "best"
    LearnStatus status = LearnStatus::kRunning;
    int clamped = 0;
  };
  /// Observes the outputs Y produced by weights(), then applies the update
  /// (unless stopped). After a stop, weights() is reset to bestWeights().
  Step observe(const Eigen::VectorXd& Y);
  /// Marks a plant failure: stops and restores the best weights.
  void failPlant();

  /// Extension: backtracking step control (FilcConfig::StepControl::kBacktrack).
  /// When enabled, observe() accepts a trial only if its metric is below the best
  /// one; otherwise the next weights are best + scale L W E_best with the scale
  /// multiplied by `shrink`. A rejected trial counts as a growth for the divergence
  /// stop. Weights never continue from a trial worse than the best.
  void enableStepControl(double shrink);
  double stepScale() const { return scale_; }
  /// Whether the last observed trial was accepted (always true without step control).
  bool lastAccepted() const { return last_accepted_; }
  /// Weights of the last observed trial (the ones whose outputs were passed to observe()).
  const Eigen::VectorXd& lastTrialWeights() const { return last_trial_; }
  /// Consecutive trials that did not improve on the best (step control) / grew (plain).
  int growCount() const { return grow_count_; }
  /// Step control: after setGain(), recompute the pending trial from the best weights
  /// with the new gain and step scale `scale` (no-op without step control or history).
  void replanFromBest(double scale);

 private:
  Eigen::MatrixXd L_;
  Eigen::VectorXd ybar_;
  Eigen::VectorXd w_;
  double bound_;
  int divergence_k_;
  Eigen::VectorXd alpha_;
  Eigen::VectorXd best_alpha_;
  double best_metric_;
  double best_mae_;
  double last_metric_;
  int grow_count_ = 0;
  std::int64_t clamp_count_ = 0;
  bool step_control_ = false;
  double shrink_ = 0.5;
  double scale_ = 1.0;
  bool last_accepted_ = true;
  Eigen::VectorXd best_we_;
  Eigen::VectorXd last_trial_;
  Eigen::MatrixXd K_;  // input cost; empty = none
  Eigen::VectorXd clampStep(Eigen::VectorXd next, int* clamped);
  LearnStatus status_ = LearnStatus::kRunning;
};

/// Learned weights with the basis they belong to (JSON "pronk.ilc_weights/1").
struct WeightsFile {
  Eigen::VectorXd alpha;
  double variance_s2 = 0.0;
  std::vector<int> instance_nodes;
  double t_touchdown_s = 0.0;
  double t_takeoff_s = 0.0;
  bool add_nominal = true;
  std::string mode;  ///< "episodic" or "continuous"
  std::string note;
};
/// The weights file of `alpha` for `problem`'s basis (variance, instances, stance window).
WeightsFile weightsFileFor(const FilcProblem& problem, const Eigen::VectorXd& alpha,
                           const std::string& mode, const std::string& note);
/// Written atomically (temporary file + rename): never a half-written weights file.
void saveWeights(const WeightsFile& w, const std::string& path);
WeightsFile loadWeights(const std::string& path);

}  // namespace pronk::learner
