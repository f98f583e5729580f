# Planner case "ego_real": the elastic case (planner/config/elastic.yaml, thesis Table I / II)
# re-planned on the real E-Go joint model of sim/config/ego_real.yaml (issue 21). Format:
# docs/planner.md ("The ego_real case"). Angles follow pronk/common/robot_layout.hpp.
# The plant has springs 16 (thigh) / 6 (calf) N m/rad per joint AND a PD (Kp 60, Kd 1) on every
# joint around the same rest posture (q_ref = spring rest = [45, -90] deg), so a lumped sagittal
# pair is 2 x (16 + 60) = 152 (thigh) / 2 x (6 + 60) = 132 (calf) N m/rad; the plan's u is then the
# feedforward the learner adds (the motor delivers PD + u, clamped at 23.7 / 35.55 N m per joint).
# Kd (2 N m s/rad per pair) and leg masses are not in the 2D model.
case: ego_real
model:
  m_kg: 12.013          # total robot mass
  J_kgm2: 0.103         # total pitch inertia
  g_mps2: 9.81
  l_thigh_m: 0.213
  l_calf_m: 0.213
  l_trunk_m: 0.188      # half trunk length (CoM to hip)
  l_virt_m: 0.301       # virtual TSLIP leg, sqrt(l_thigh^2 + l_calf^2)
  theta_virt_deg: 13.0  # virtual touchdown leg angle
  # Per sagittal joint [hind_thigh, hind_calf, front_thigh, front_calf], a left/right pair
  # lumped: 2 x (spring + Kp) of ego_real.yaml.
  k_Nm_per_rad: [152.0, 132.0, 152.0, 132.0]
  # Rest posture of the springs and of the PD reference (ego_real.yaml spring_rest_rad).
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
  # h >= 2.7 ms: a stride of >= 0.405 s like the elastic plan (the optimum sits on this bound). With the elastic case's 1 ms lower
  # bound the stiffer legs give a 0.231 s stride at 1.73 m/s whose PD + u reaches 103 / 91 N m on
  # the calf pairs (limit 71.1); with this bound PD + u stays <= 58.7 / 64.4 N m along the plan.
  h_s: [0.0027, 0.01]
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
  h_init_s: 0.0028     # 0.003 converges to another local optimum (CoT 0.179, front calf PD + u 82.6 N m)
# The theta sweep's search (pronk-plan --sweep, default strategy): cold seeds at every
# 2nd angle over 2 workers, at every angle over 2 more, at every 5th in one; the lowest CoT per
# angle of all five (docs/planner.md, "Issue 12, third pass"). Not read by single solves.
sweep:
  seed_every: [2, 1, 5]
  workers: [2, 2, 1]
