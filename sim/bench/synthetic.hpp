// Synthetic open-loop pronking stride used by bench, tests and the
// convergence study until planner/examples/*.json exist: apex state, 150
// uniform nodes, constant push-off torques during the stance nodes 50..100.
#pragma once

#include "pronk/common/plan.hpp"

namespace pronk::sim {

inline Plan syntheticPronkPlan(double stride_s = 0.4, double z0_m = 0.36, double xd0_mps = 0.4) {
  Plan p;
  p.case_name = "synthetic";
  p.N = 150;
  p.n_td = 50;
  p.n_to = 100;
  p.h = stride_s / p.N;
  p.params.k_Nm_per_rad = {100, 100, 100, 100};
  p.params.theta0_rad = {M_PI / 4, -M_PI / 2, M_PI / 4, -M_PI / 2};
  for (int k = 0; k <= p.N; ++k) {
    const double t = k * p.h;
    p.t.push_back(t);
    // A nominal reference: ballistic apex-to-apex shape (only used for MAE).
    const double phase = t / stride_s;
    // apex (zd = 0) at both ends, 4 cm lower in mid-stance
    p.x.push_back({xd0_mps * t, z0_m - 0.02 * (1.0 - std::cos(2.0 * M_PI * phase)), 0.0, xd0_mps,
                   -0.02 * 2.0 * M_PI / stride_s * std::sin(2.0 * M_PI * phase), 0.0});
    p.joint_angles.emplace_back(std::nullopt);
  }
  for (int k = 0; k < p.N; ++k) {
    const bool stance = k >= p.n_td && k < p.n_to;
    // sagittal [hind_thigh, hind_calf, front_thigh, front_calf]: extend the legs in stance
    p.u.push_back(stance ? SagittalInput{-3.0, 10.0, -3.0, 10.0} : SagittalInput{0, 0, 0, 0});
  }
  p.solver.status = "synthetic";
  return p;
}

}  // namespace pronk::sim
