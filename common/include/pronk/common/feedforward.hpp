// Feedforward profile executed inside a plant (sim or hardware bridge), so an
// episode needs one message rather than one per control tick.
//
// Sagittal torque at time t (seconds since the profile's time origin):
//   u(t) = nominal(t) + pi(t) * alpha
// nominal(t): optional piecewise-constant torque samples (e.g. the plan's u_n
// on its grid), zero outside [0, t_nominal_end).
// pi(t) alpha: the fILC basis of thesis Eq. 26-27. Column i is a Gaussian with
// mean means_s[i] and variance variance_s2, feeding sagittal input (i mod 4),
// active only in [t_touchdown_s, t_takeoff_s].
#pragma once

#include <array>
#include <string>
#include <vector>

#include "pronk/common/robot_layout.hpp"

namespace pronk {

struct FeedforwardProfile {
  // Gaussian basis
  double t_touchdown_s = 0.0;
  double t_takeoff_s = 0.0;
  double variance_s2 = 4e-4;
  std::vector<double> means_s;  // one per basis column
  std::vector<double> weights;  // alpha, same length as means_s, N m (per unit basis area)
  // Nominal torques, ZOH on a uniform grid starting at t = 0.
  double nominal_dt_s = 0.0;  // 0 = no nominal part
  std::vector<std::array<double, kNumSagittalInputs>> nominal_Nm;

  /// Means evenly spaced in [t_td, t_to] (inclusive), n_columns of them.
  static std::vector<double> evenlySpacedMeans(double t_td, double t_to, int n_columns);

  /// Value of the i-th Gaussian at t (0 outside stance window).
  double basis(int column, double t) const;

  /// Sagittal input index driven by basis column i (thesis Eq. 27).
  static int inputOfColumn(int column) { return column % kNumSagittalInputs; }

  /// Sagittal torques at time t since the profile origin. No allocation.
  std::array<double, kNumSagittalInputs> evaluate(double t) const;

  /// Throws std::invalid_argument naming the field when sizes/values are inconsistent or NaN.
  void validate() const;
};

}  // namespace pronk
