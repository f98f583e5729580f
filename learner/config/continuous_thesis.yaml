# Continuous fILC exactly as in the thesis simulation (Sec. VIII-C): Q = 0.05 I, S = I,
# sigma^2 = 0.001, s = (0, 10, 1, 2, 2, 1), trunk-origin outputs, the thesis simulation plant
# (50 Nm/rad passive springs). Every key is required; unknown keys are rejected.
filc:
  instance_nodes: [75, 100, 150]
  variance_s2: 0.001
  q: 0.05
  s: 1.0
  w_scale: [0, 10, 1, 2, 2, 1]
  add_nominal: true
  excitation_amplitude_Nms: 0.05
  central_differences: false
  weight_bound_Nms: 20.0
  divergence_iterations: 25
  double_stride: false
  output_point: trunk_origin
  sim_config: sim/config/default.yaml
