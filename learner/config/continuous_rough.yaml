# Continuous fILC on seeded rough terrain, starting from the flat-terrain weights (issue 5 target:
# >= 8 m in 110 strides without a fall). Same as config/continuous.yaml (CoM outputs, S = I,
# sigma^2 0.001, feedforward projected onto the actuator limits, |alpha_i| <= 1 N m s, s_xd 6,
# plant sim/config/ego_real.yaml, ROS34PW2) except one key:
#   q 0.05 -> 0.025  (smaller steps: rough terrain adds stride-to-stride noise to the error)
# Measured (docs/learner.md "Continuous learning that learns", issue 21): flat weights of the
# default flat run, rough +-2 cm, seeds 1-5, both elastic plans (committed example and the
# demo's re-plan): 110 strides, 0 falls in 10 runs, 6.0-8.8 m, feedforward within the limits.
# With q 0.05 (the flat default) the re-plan's seed 4 ended 0.6 m behind its start.
filc:
  instance_nodes: [75, 100, 150]
  variance_s2: 0.001
  q: 0.025
  s: 1.0
  w_scale: [0, 10, 1, 6, 2, 1]       # x, z, pitch, xd, zd, pitch_rate (thesis: 0, 10, 1, 2, 2, 1)
  add_nominal: true
  excitation_amplitude_Nms: 0.05
  central_differences: false
  weight_bound_Nms: 1.0
  divergence_iterations: 50          # as config/continuous.yaml
  double_stride: false
  output_point: com
  sync_touchdown: false              # extension: stance basis starts at the detected touchdown
  feedforward_limit: project         # extension: project every update onto the actuator limits
  sim_config: sim/config/ego_real.yaml
