# Continuous fILC (thesis Sec. VI-C / VIII-C): no reset between strides, x not learned
# (s_x = 0), S = I, sigma^2 = 0.001, learned on top of the plan torques, as in the thesis.
# Plant: the thesis HARDWARE model (E-Go springs 16/6 Nm/rad + PD-impedance Kp 60 / Kd 1 on all
# joints, thesis Eq. 30: sim/config/ego_real.yaml, ROS34PW2 since issue 21); with the 50 Nm/rad
# passive springs of the thesis simulation the robot falls within ~11 strides.
# Default = best measured (docs/learner.md "Continuous learning that learns", issue 21):
#   feedforward_limit: project  every update is projected onto the weights whose feedforward
#                               stays within the sagittal motor limits (47.4 / 71.1 N m; a QP per
#                               input), so no wind-up builds behind a saturation. With `clip`
#                               (before) 9 of 12 runs fell on ego_real ROS34PW2; with project
#                               0 of 36 (two plans, flat + rough seeds 1-11, two steps).
#   q 0.025 -> 0.05, weight_bound_Nms 2 -> 1, s_xd 3 -> 6: last-10 / first-10 MAE 0.68-0.70 mean
#                               (worst 0.76) against 0.76-0.78 with project alone.
# The halving of the MAE (issue 21 goal) is not reached: docs/learner.md says why.
# The thesis-exact tuning is config/continuous_thesis.yaml.
filc:
  instance_nodes: [75, 100, 150]
  variance_s2: 0.001
  q: 0.05
  s: 1.0
  w_scale: [0, 10, 1, 6, 2, 1]       # x, z, pitch, xd, zd, pitch_rate (thesis: 0, 10, 1, 2, 2, 1)
  add_nominal: true
  excitation_amplitude_Nms: 0.05
  central_differences: false
  weight_bound_Nms: 1.0              # |alpha_i| <= 1 N m s (was 2; 20 before issue 21)
  divergence_iterations: 50          # strides are noisy (no reset); at the constrained fixed point the
                                     # weighted MAE creeps up ~2e-4 per stride (25 stopped a run at 99)
  double_stride: false
  output_point: com
  sync_touchdown: false              # extension: stance basis starts at the detected touchdown
  feedforward_limit: project         # extension: project every update onto the actuator limits
  sim_config: sim/config/ego_real.yaml
