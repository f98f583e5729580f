# Continuous fILC on seeded rough terrain, starting from the flat-terrain weights (issue 5 target:
# >= 8 m in 110 strides without a fall). Same as config/continuous.yaml (CoM outputs, Q 0.025 I,
# S = I, sigma^2 0.001, plant sim/config/ego_real.yaml) except two keys:
#   weight_bound_Nms 20 -> 1.0  (each Gaussian weight clamped to |alpha_i| <= 1 N m s, ~20 N m peak;
#                               this also clamps the transferred flat weights, up to 3.3 N m s, which
#                               from standstill over-push the robot into a pitch fall in 8 strides)
#   w_scale s_xd 3 -> 4        (more weight on the forward speed error)
# Measured (docs/learner.md "Rough terrain"): flat weights of the default flat run, rough +-2 cm,
# 110 strides, no fall on every seed tried (1, 2, 3, 5, 7 with both plan files); distance
# >= 8 m on 7 of those 10 runs (seed 3: 9.06 m / 9.33 m), 7.47-7.97 m on the others.
filc:
  instance_nodes: [75, 100, 150]
  variance_s2: 0.001
  q: 0.025
  s: 1.0
  w_scale: [0, 10, 1, 4, 2, 1]       # x, z, pitch, xd, zd, pitch_rate (thesis: 0, 10, 1, 2, 2, 1)
  add_nominal: true
  excitation_amplitude_Nms: 0.05
  central_differences: false
  weight_bound_Nms: 1.0
  divergence_iterations: 25          # strides are noisy (no reset): a longer window
  double_stride: false
  output_point: com
  sync_touchdown: false              # extension: stance basis starts at the detected touchdown
  sim_config: sim/config/ego_real.yaml
