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

  /// Throws std::invalid_argument naming the field when sizes/values are inconsistent or NaN,
  /// or when evaluate() could not index the nominal grid exactly (nominal_dt_s below
  /// kMinNominalDt_s, grid end not finite) or a Gaussian's peak is not finite.
  void validate() const;

  static constexpr double kMinNominalDt_s = 1e-6;
  static constexpr double kMinVariance_s2 = 1e-12;
};

/// Why a plant refuses a profile; each reason is counted separately (/pronk/diagnostics keys
/// feedforward_rejected.<name>).
enum class FeedforwardReject : int {
  kNone = 0,
  kShape,       ///< means/weights lengths differ, nominal_torque not a multiple of 4
  kColumns,     ///< more basis columns than FeedforwardLimits::max_columns
  kSamples,     ///< more nominal samples than FeedforwardLimits::max_samples
  kNonFinite,   ///< NaN / infinity in any field
  kTimeStep,    ///< nominal_dt_s outside [dt_min_s, dt_max_s]
  kVariance,    ///< variance_s2 <= 0 or below kMinVariance_s2
  kWindow,      ///< execution window longer than max_window_s, or takeoff before touchdown
  kTorque,      ///< analytic torque bound above the limit
  kTimeOrigin,  ///< unknown time_origin
  kStartTime,   ///< time origin too far in the future / the window already over
  kMalformed,   ///< CDR payload that does not deserialize
  kExpired,     ///< waited for its touchdown / apex longer than the start-delay limit
  kCount
};
const char* feedforwardRejectName(FeedforwardReject r);

/// Hard limits a plant applies to every received profile (stride-sized defaults).
struct FeedforwardLimits {
  int max_columns = 64;    ///< basis columns (a stride uses 12..36)
  int max_samples = 4096;  ///< nominal samples (a plan has 150)
  double dt_min_s = 1e-4;  ///< nominal grid step range
  double dt_max_s = 0.05;
  double max_window_s = 2.0;  ///< execution window [0, max(t_takeoff, dt x samples)]
  /// Bound on |u_i(t)| per sagittal input (e.g. 2 x joint clamp / kSagittalTorqueShare).
  std::array<double, kNumSagittalInputs> max_abs_torque_Nm{{100.0, 100.0, 100.0, 100.0}};
};

struct FeedforwardCheck {
  FeedforwardReject reason = FeedforwardReject::kNone;
  std::string detail;         ///< human-readable, names the field
  double window_end_s = 0.0;  ///< max(t_takeoff, dt x samples) when accepted
  /// Proven bound on |u_i(t)| over all t (conservative, see checkFeedforward).
  std::array<double, kNumSagittalInputs> torque_bound_Nm{};
  bool ok() const { return reason == FeedforwardReject::kNone; }
};

/// Exact and cheap acceptance test: sizes, finiteness, grid step and window against `limits`,
/// then an analytic bound on |u_i(t)| over all t, checked against max_abs_torque_Nm:
///   outside the stance window: the largest nominal sample whose ZOH interval reaches there;
///   inside: on cells of width h around <= 2048 grid points t_g,
///     max over the cell's nominal samples (or 0 beyond the grid) of |nominal_k,i + S_i(t_g)|
///     + L_i h / 2,
/// S_i the signed Gaussian sum, L_i = sum |w_c| peak e^-1/2 / sigma a bound on its slope; plus
/// each single Gaussian's peak |w_c| / (sigma sqrt(2 pi)). Conservative by at most L_i h / 2
/// (h <= sigma / 16 unless the 2048-point cap applies) and the ZOH steps inside one cell.
/// Cost O(columns + samples) plus <= 2048 x columns exp(). Never throws.
FeedforwardCheck checkFeedforward(const FeedforwardProfile& p, const FeedforwardLimits& limits);

}  // namespace pronk
