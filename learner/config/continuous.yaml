# Continuous fILC (thesis Sec. VI-C / VIII-C): no reset between strides,
# x not learned (W = diag(s, s, s), s = (0, 10, 1, 2, 2, 1)), Q = 0.05 I, S = I,
# sigma^2 = 0.001. Every key is required; unknown keys are rejected.
filc:
  instance_nodes: [75, 100, 150]
  variance_s2: 0.001
  q: 0.05
  s: 1.0
  w_scale: [0, 10, 1, 2, 2, 1]       # x, z, pitch, xd, zd, pitch_rate
  add_nominal: true
  excitation_amplitude_Nms: 0.05
  central_differences: false
  weight_bound_Nms: 20.0
  divergence_iterations: 25          # strides are noisy (no reset): a longer window
  double_stride: false
