# Continuous fILC (thesis Sec. VI-C / VIII-C): no reset between strides, x not learned
# (s_x = 0), S = I, sigma^2 = 0.001, learned on top of the plan torques, as in the thesis.
# Default = best measured (docs/learner.md "Continuous"): whole-body CoM outputs, Q = 0.025 I
# (thesis sim 0.05, hardware 0.01), s = (0, 10, 1, 3, 2, 1) (thesis s_xd = 2) on the thesis
# HARDWARE plant model (E-Go springs 16/6 Nm/rad + PD-impedance Kp 60 / Kd 1 on all joints,
# thesis Eq. 30: sim/config/ego_real.yaml); with the 50 Nm/rad passive springs of the thesis
# simulation the robot falls within ~11 strides.
# Actuator limits (issue 21): the feedforward the plant receives is saturated sample by sample at
# the sagittal motor limits (47.4 / 71.1 N m, feedforward_limit: clip) and every weight is bounded
# by 2 N m s (weight_bound_Nms, was 20), which bounds the wind-up behind the saturation: no fall
# in 110 strides on flat and rough seeds 1-5 (before: falls on 4 of the 5 rough seeds, hind-calf
# feedforward up to 131 N m).
# The thesis-exact tuning is config/continuous_thesis.yaml.
filc:
  instance_nodes: [75, 100, 150]
  variance_s2: 0.001
  q: 0.025
  s: 1.0
  w_scale: [0, 10, 1, 3, 2, 1]       # x, z, pitch, xd, zd, pitch_rate (thesis: 0, 10, 1, 2, 2, 1)
  add_nominal: true
  excitation_amplitude_Nms: 0.05
  central_differences: false
  weight_bound_Nms: 2.0              # wind-up bound behind the saturation (was 20)
  divergence_iterations: 25          # strides are noisy (no reset): a longer window
  double_stride: false
  output_point: com
  sync_touchdown: false              # extension: stance basis starts at the detected touchdown
  feedforward_limit: clip            # extension: saturate the feedforward at the actuator limits
  sim_config: sim/config/ego_real.yaml
