# Planner case "elastic" (thesis Table I / Table II). Format: docs/planner.md.
# Angles follow pronk/common/robot_layout.hpp: rotations about +y, positive
# pitch = nose down (thesis alpha = -pitch), positive thigh swings the foot
# backward, calf negative with the knee behind the hip.
case: elastic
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
  h_s: [0.001, 0.01]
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
# The theta sweep's search (pronk-plan --sweep, default strategy; docs/planner.md, "Issue 12,
# fifth pass"): nine cold seeds, from each a continuation chain up to up_to_deg and down to
# down_to_deg, the lowest CoT per angle; seed_group 0 and 1 run in the two processes of
# --jobs 2 (~1000 Ipopt iterations each). The chains are the cheapest cover of the all-chains
# table (bench_planner sweep --all-chains, planner/scripts/plan_chains.py) that keeps every
# angle within 0.9 % of the lowest CoT found. `search: every` runs the third pass's wider
# search instead (cold seeds at every 2nd angle over 2 groups, at every angle over 2 more, at
# every 5th in one; ~8300 iterations). Not read by single solves.
sweep:
  search: chains
  seeds_deg:   [6, 8, 10, 13, 5, 7, 11, 17, 30]
  up_to_deg:   [6, 20, 15, 18, 7, 10, 11, 17, 30]
  down_to_deg: [5, 8, 8, 13, 5, 7, 9, 16, 21]
  seed_group:  [0, 0, 0, 0, 1, 1, 1, 1, 1]
  seed_every: [2, 1, 5]
  workers: [2, 2, 1]
