// Actuator saturation the continuous learner knows about (extension, docs/learner.md
// "Feedforward limits"): the plant clamps every motor torque at its limit, so a learned
// feedforward beyond the sagittal limit (2 x joint limit / kSagittalTorqueShare pair) only
// winds the weights up. After each update the weights are projected (Euclidean, the metric
// of S = s I) onto the set where the profile u_i(t) = nominal_i(t) + pi_i(t) alpha stays
// within +-limit_i on a fine grid of the stance window (projected ILC: the next stride's error
// is the one of the torques the motors can give).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <vector>

#include "pronk/common/robot_layout.hpp"
#include "pronk/learner/filc.hpp"

namespace pronk::learner {

using SagittalLimits = std::array<double, kNumSagittalInputs>;

/// Sagittal torque limits of a plant whose joints clamp at `joint_limit_Nm` (hip, thigh, calf):
/// each sagittal input drives a left/right pair that carries kSagittalTorqueShare each.
SagittalLimits sagittalTorqueLimits(const std::array<double, 3>& joint_limit_Nm);

class FeedforwardLimiter {
 public:
  /// Grid of `grid_dt_s` over the problem's stance window (both ends included). A limit <= 0
  /// throws std::invalid_argument naming the input. Where the nominal torque alone exceeds the
  /// limit, the bound there is the nominal's magnitude (the Gaussians may only reduce it).
  FeedforwardLimiter(const FilcProblem& problem, const SagittalLimits& limit_Nm,
                     double grid_dt_s = 5e-4);

  const SagittalLimits& limits() const { return limit_; }
  /// max_t |u_i(t)| of problem.profile(alpha) over the whole profile (nominal outside stance too).
  SagittalLimits peak(const Eigen::VectorXd& alpha) const;
  /// Projects alpha onto the feasible set (Dykstra's alternating projections, exact to ~1e-9
  /// N m). Returns how many columns changed; alpha is left unchanged when already feasible.
  int project(Eigen::VectorXd& alpha) const;
  /// The profile of `alpha` saturated at the limits sample by sample: a ZOH profile on the
  /// nominal grid / `subdivisions` (Gaussian weights zero, stance window kept), each sample the
  /// value at its cell's midpoint clamped to +-limit.
  /// Back-calculation (anti-windup) for the clipped profile: replaces alpha by the weights whose
  /// Gaussians best fit (least squares on the stance grid) what the clipped profile adds to the
  /// nominal, so the weights do not keep growing where the saturation absorbs them. Returns the
  /// number of inputs whose profile was clipped (alpha unchanged for the others).
  int backCalculate(Eigen::VectorXd& alpha) const;
  FeedforwardProfile clipped(const Eigen::VectorXd& alpha, int subdivisions = 5) const;

 private:
  struct Input {
    std::vector<int> columns;  ///< basis columns feeding this input
    Eigen::MatrixXd G;         ///< rows: basis values at grid points (columns.size() wide)
    Eigen::VectorXd upper;     ///< G a <= upper  (limit - nominal)
    Eigen::VectorXd lower;     ///< G a >= lower  (-limit - nominal)
  };
  const FilcProblem& problem_;
  SagittalLimits limit_;
  std::vector<double> outside_peak_;  ///< |nominal| outside the stance window, per input
  std::vector<Input> inputs_;
};

}  // namespace pronk::learner
