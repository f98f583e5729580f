# App. B double stride: the single-stride reference repeated once in x,
# instances {50, 100, 150, 225, 250, 300}, 36 basis columns over both stances.
filc:
  instance_nodes: [50, 100, 150, 225, 250, 300]
  variance_s2: 0.0004
  q: 1.0
  s: 1.0
  w_scale: [1, 1, 1, 1, 1, 1]
  add_nominal: true
  excitation_amplitude_Nms: 0.05
  central_differences: false
  weight_bound_Nms: 20.0
  divergence_iterations: 8
  double_stride: true
