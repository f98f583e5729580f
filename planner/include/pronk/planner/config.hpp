// Planner configuration: model parameters (Table I), grid and bounds
// (Table II) and solver options, loaded strictly from YAML
// (planner/config/elastic.yaml, stiff.yaml; format in docs/planner.md).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "pronk/planner/contact.hpp"
#include "pronk/planner/losses.hpp"
#include "pronk/planner/model.hpp"

namespace pronk::planner {

/// Closed interval [lo, hi] of one bounded quantity.
struct Bounds {
  double lo = 0.0;
  double hi = 0.0;
};

/// Table II, in the robot_layout convention (thesis alpha = -pitch, so the
/// printed alpha in [0, 5] becomes pitch in [-5, 0], alphad in [0, 2]
/// becomes pitch_rate in [-2, 0]).
struct BoundsConfig {
  Bounds h_s{0.001, 0.01};
  Bounds x_m{0.0, 2.0};
  Bounds z_m{0.0, 2.0};
  Bounds pitch_rad{-5.0, 0.0};
  Bounds xd_mps{0.0, 5.0};
  Bounds zd_mps{-2.0, 2.0};
  Bounds pitch_rate_radps{-2.0, 0.0};
  /// |tau| limits [hind_thigh, hind_calf, front_thigh, front_calf] (2 x Go1).
  std::array<double, 4> tau_max_Nm{47.4, 71.1, 47.4, 71.1};
};

struct SolverConfig {
  double tol = 1e-8;
  double constr_viol_tol = 1e-8;
  int max_iter = 3000;
  int print_level = 0;
  std::string hessian = "exact";         // exact | limited-memory
  std::string mu_strategy = "adaptive";  // adaptive | monotone
  double h_init_s = 0.0025;              // initial guess of the time step
  double feasibility_tol = 1e-6;         // max violation accepted as "feasible"
  // direct | lifted: stance kinematics derivatives evaluated in 4 variables and lifted by the
  // chain rule (~45 % fewer instructions per derivative pass; other rounding, other paths).
  std::string derivatives = "direct";
};

/// The theta sweep's search (`pronk-plan --sweep`, default strategy; docs/planner.md "Sweep").
struct SweepConfig {
  // Search k: cold seeds at every seed_every[k]-th angle (and the last), dealt alternately over
  // workers[k] worker processes; every worker of every search runs its own continuation and
  // the lowest CoT per angle over all of them is kept. Different seeds start other chains,
  // i.e. other branches of local minima.
  std::vector<int> seed_every{2};
  std::vector<int> workers{2};
  int lookahead = 0;  // steps a continuation goes on from a result that did not beat the best
};

/// The one allowed range of the virtual touchdown leg angle theta_virt [deg], used by the YAML
/// key model.theta_virt_deg, pronk-plan --theta-virt / --sweep and the planner node's request.
inline constexpr double kThetaVirtMinDeg = 1.0;
inline constexpr double kThetaVirtMaxDeg = 45.0;

struct PlannerConfig {
  std::string case_name = "elastic";
  ModelParams model;
  int N = 150;
  int n_td = 50;
  int n_to = 100;
  BoundsConfig bounds;
  SolverConfig solver;
  SweepConfig sweep;
  /// Model option (issue 13): losses the thesis objective does not price; absent = thesis.
  LossModelConfig losses;
  /// Model option (issue 13): unilateral contact and a friction cone; absent = thesis.
  ContactModelConfig contact;

  /// Throws ConfigError naming the offending field.
  void validate() const;
};

/// Loads a planner YAML file strictly (unknown/missing keys and out-of-range
/// values throw pronk::ConfigError naming the key).
PlannerConfig loadPlannerConfig(const std::string& filename);
/// Same, from YAML text (used by tests and the DDS service).
PlannerConfig parsePlannerConfig(const std::string& yaml_text,
                                 const std::string& origin = "<text>");

}  // namespace pronk::planner
