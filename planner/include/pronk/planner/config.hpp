// Planner configuration: model parameters (Table I), grid and bounds
// (Table II) and solver options, loaded strictly from YAML
// (planner/config/elastic.yaml, stiff.yaml; format in docs/planner.md).
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "pronk/common/archive.hpp"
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

  template <class A>
  void serialize(A& a) {
    a.interval("h_s", h_s.lo, h_s.hi, cfg::positive());
    a.interval("x_m", x_m.lo, x_m.hi);
    a.interval("z_m", z_m.lo, z_m.hi);
    a.interval("pitch_rad", pitch_rad.lo, pitch_rad.hi);
    a.interval("xd_mps", xd_mps.lo, xd_mps.hi);
    a.interval("zd_mps", zd_mps.lo, zd_mps.hi);
    a.interval("pitch_rate_radps", pitch_rate_radps.lo, pitch_rate_radps.hi);
    a.field("tau_max_Nm", tau_max_Nm, cfg::nonNegative());
  }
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

  template <class A>
  void serialize(A& a) {
    a.field("tol", tol, cfg::in(1e-14, 1e-2));
    a.field("constr_viol_tol", constr_viol_tol, cfg::in(1e-14, 1e-2));
    a.field("max_iter", max_iter, cfg::in(1, 100000));
    a.field("print_level", print_level, cfg::in(0, 12));
    a.choice("hessian", hessian, {{"exact", "exact"}, {"limited-memory", "limited-memory"}});
    a.choice("mu_strategy", mu_strategy, {{"adaptive", "adaptive"}, {"monotone", "monotone"}});
    a.field("h_init_s", h_init_s, cfg::positive());
    a.field("feasibility_tol", feasibility_tol, cfg::in(1e-14, 1.0));
    a.choice("derivatives", derivatives, {{"direct", "direct"}, {"lifted", "lifted"}});
  }
};

/// The one allowed range of the virtual touchdown leg angle theta_virt [deg], used by the YAML
/// key model.theta_virt_deg, pronk-plan --theta-virt / --sweep and the planner node's request.
inline constexpr double kThetaVirtMinDeg = 1.0;
inline constexpr double kThetaVirtMaxDeg = 45.0;

/// The theta sweep's search (`pronk-plan --sweep`, default strategy; docs/planner.md "Sweep").
struct SweepConfig {
  // Search k: cold seeds at every seed_every[k]-th angle (and the last), dealt alternately over
  // workers[k] worker processes; every worker of every search runs its own continuation and
  // the lowest CoT per angle over all of them is kept. Different seeds start other chains,
  // i.e. other branches of local minima.
  std::vector<int> seed_every{2};
  std::vector<int> workers{2};
  int lookahead = 0;  // steps a continuation goes on from a result that did not beat the best
  // search "every": the seed_every/workers groups above. "chains": cold seeds at seeds_deg
  // (each at the nearest angle of the sweep's grid), from seed i one continuation chain up to
  // up_to_deg[i] and one down to down_to_deg[i] (every step kept if it is the lowest there),
  // seed i in group seed_group[i], group k in process k mod --jobs (docs/planner.md, "Issue
  // 12, fifth pass": elastic.yaml's chains are the cheapest cover of the all-chains table).
  std::string search = "every";
  std::vector<double> seeds_deg{13.0};
  std::vector<double> up_to_deg{13.0};
  std::vector<double> down_to_deg{13.0};
  std::vector<int> seed_group{0};

  template <class A>
  void serialize(A& a) {
    a.field("seed_every", seed_every, cfg::in(1, 1000));
    a.field("workers", workers, cfg::in(1, 1000));
    a.field("lookahead", lookahead, cfg::in(0, 100));
    a.choice("search", search, {{"every", "every"}, {"chains", "chains"}});
    a.field("seeds_deg", seeds_deg, cfg::in(kThetaVirtMinDeg, kThetaVirtMaxDeg));
    a.field("up_to_deg", up_to_deg, cfg::in(kThetaVirtMinDeg, kThetaVirtMaxDeg));
    a.field("down_to_deg", down_to_deg, cfg::in(kThetaVirtMinDeg, kThetaVirtMaxDeg));
    a.field("seed_group", seed_group, cfg::in(0, 1000));
  }
};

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

  /// The one field list of the planner YAML (docs/planner.md "Config"): model and case are
  /// required, the other sections optional (absent keys keep the defaults above).
  template <class A>
  void serialize(A& a) {
    constexpr double kDeg = M_PI / 180.0;
    a.field("case", case_name, cfg::required());
    a.group(
        "model",
        [&](auto& m) {
          ModelParams& p = model;
          m.field("m_kg", p.m_kg, cfg::positive().required());
          m.field("J_kgm2", p.J_kgm2, cfg::positive().required());
          m.field("g_mps2", p.g_mps2, cfg::positive().required());
          m.field("l_thigh_m", p.l_thigh_m, cfg::in(0.01, 2.0).required());
          m.field("l_calf_m", p.l_calf_m, cfg::in(0.01, 2.0).required());
          m.field("l_trunk_m", p.l_trunk_m, cfg::in(0.01, 2.0).required());
          m.field("l_virt_m", p.l_virt_m, cfg::in(0.01, 2.0).required());
          m.field("theta_virt_deg", p.theta_virt_rad,
                  cfg::in(kThetaVirtMinDeg, kThetaVirtMaxDeg).required().scaled(kDeg));
          m.field("k_Nm_per_rad", p.k_Nm_per_rad, cfg::nonNegative().required());
          m.field("theta0_deg", p.theta0_rad, cfg::in(-180.0, 180.0).required().scaled(kDeg));
        },
        cfg::required());
    a.group("grid", [&](auto& g) {
      g.field("N", N, cfg::in(3, 2000));
      g.field("n_td", n_td, cfg::in(1, 2000));
      g.field("n_to", n_to, cfg::in(2, 2000));
    });
    a.section("bounds", bounds);
    a.section("solver", solver);
    a.section("sweep", sweep);
    a.group("losses", [&](auto& l) {
      l.field("takeoff_spring", losses.takeoff_spring, cfg::in(0.0, 10.0));
      l.field("touchdown_spring", losses.touchdown_spring, cfg::in(0.0, 10.0));
      l.field("joint_damping_Nms_per_rad", losses.joint_damping_Nms_per_rad, cfg::in(0.0, 100.0));
    });
    a.group("contact",
            [&](auto& k) { k.field("friction_mu", contact.friction_mu, cfg::in(0.0, 10.0)); });
  }

  /// Throws ConfigError naming the offending field.
  void validate() const;
};

/// Loads a planner YAML file strictly (unknown/missing keys and out-of-range
/// values throw pronk::ConfigError naming the key), applies the `--set key.path=value`
/// overrides through the same field list, then validates.
PlannerConfig loadPlannerConfig(const std::string& filename,
                                const std::vector<std::string>& overrides = {});
/// Same, from YAML text (used by tests and the DDS service).
PlannerConfig parsePlannerConfig(const std::string& yaml_text,
                                 const std::string& origin = "<text>");
/// The resolved config as YAML (every key); parsePlannerConfig reads it back exactly.
std::string plannerConfigYaml(const PlannerConfig& c);

}  // namespace pronk::planner
