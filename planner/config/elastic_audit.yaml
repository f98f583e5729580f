# Planner case "elastic_audit": the elastic case (thesis Table I / II) with the loss model
# option (issue 13 goal 3, docs/energy.md "A planner model option"; pronk/planner/losses.hpp):
# the objective also counts the spring energy left at take-off and placed at touchdown by the
# massless legs and the joints' viscous damping in stance, energy the robot's motors pay and the
# thesis model gets for free. elastic.yaml stays the thesis model. Format: docs/planner.md.
# Angles follow pronk/common/robot_layout.hpp: rotations about +y, positive
# pitch = nose down (thesis alpha = -pitch), positive thigh swings the foot
# backward, calf negative with the knee behind the hip.
case: elastic_audit
model:
  m_kg: 12.013          # total robot mass
  J_kgm2: 0.103         # total pitch inertia
  g_mps2: 9.81
  l_thigh_m: 0.213
  l_calf_m: 0.213
  l_trunk_m: 0.188      # half trunk length (CoM to hip)
  l_virt_m: 0.301       # virtual TSLIP leg, sqrt(l_thigh^2 + l_calf^2)
  theta_virt_deg: 13.0  # virtual touchdown leg angle
  # Per sagittal joint [hind_thigh, hind_calf, front_thigh, front_calf];
  # the 2D model lumps a left/right pair (2 x the 50 Nm/rad of one joint).
  k_Nm_per_rad: [100.0, 100.0, 100.0, 100.0]
  # Spring rest posture: foot directly below the hip, knee 90 deg pointing
  # back (Table I's -135 deg thigh / 45 deg calf in the thesis' frame).
  theta0_deg: [45.0, -90.0, 45.0, -90.0]
grid:
  N: 150
  n_td: 50
  n_to: 100
# Table II, converted to this convention (thesis alpha = -pitch), with ONE
# override: the printed alphad in [0, 2] (pitch_rate in [-2, 0]) together with
# periodicity forces pitch_rate = 0 at every node, and with RK4 and
# zero-order-hold torques the elastic stride is then infeasible at the 1e-6
# level (docs/planner.md). The code default (BoundsConfig) is as printed.
bounds:
  # h >= 2 ms (printed: 1 ms): from the cold start with 1 ms the loss model ends in a local
  # minimum at the bound (h = 1 ms, a 0.15 s stride, CoT 0.384) that the learner cannot track
  # (diverges at MAE 1.8e-2); with 2 ms it finds h = 2.47 ms, CoT 0.3755 (docs/energy.md).
  h_s: [0.002, 0.01]
  x_m: [0.0, 2.0]
  z_m: [0.0, 2.0]
  pitch_rad: [-5.0, 0.0]
  xd_mps: [0.0, 5.0]
  zd_mps: [-2.0, 2.0]
  pitch_rate_radps: [-2.0, 2.0]   # override of the printed [-2, 0], see docs
  tau_max_Nm: [47.4, 71.1, 47.4, 71.1]
solver:
  tol: 1.0e-8
  max_iter: 3000
  print_level: 0
  hessian: exact
  mu_strategy: adaptive
  h_init_s: 0.0025
# The theta sweep's search (pronk-plan --sweep, default strategy): cold seeds at every
# 2nd angle over 2 workers, at every angle over 2 more, at every 5th in one; the lowest CoT per
# angle of all five (docs/planner.md, "Issue 12, third pass"). Not read by single solves.
sweep:
  seed_every: [2, 1, 5]
  workers: [2, 2, 1]
# The loss model (absent = thesis objective). Weights 1: each energy counted once.
losses:
  takeoff_spring: 1.0            # 0.5 sum k (theta - theta0)^2 at take-off: dissipated in flight
  touchdown_spring: 1.0          # the same at touchdown: the passive legs are at rest in flight
  # stance: h sum b thetadot^2; a lumped pair = 2 x the 0.1 N m s/rad of sim/config/default.yaml
  joint_damping_Nms_per_rad: [0.2, 0.2, 0.2, 0.2]
