# App. B double stride with the episodic defaults' choices (measured best, docs/learner.md
# "Double stride"): CoM outputs, Gaussians replacing the plan torques, sigma^2 = 0.0002,
# Q = I, H re-identified every 5 iterations. Thesis-exact: config/double_stride.yaml.
filc:
  instance_nodes: [50, 100, 150, 225, 250, 300]
  variance_s2: 0.0002
  q: 1.0
  s: 1.0
  w_scale: [1, 1, 1, 1, 1, 1]
  add_nominal: false
  excitation_amplitude_Nms: 0.05
  central_differences: false
  weight_bound_Nms: 20.0
  divergence_iterations: 8
  double_stride: true
  output_point: com
  reidentify_every: 5
