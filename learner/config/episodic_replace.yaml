# Episodic fILC with the thesis' sigma^2 = 0.0004, Gaussians REPLACING the plan torques and
# whole-body CoM outputs (docs/learner.md: final MAE 0.0200 on the elastic plan, vs 0.0168 with
# the default sigma^2 = 0.0002). Every thesis key is required; unknown keys are rejected.
filc:
  instance_nodes: [75, 100, 150]
  variance_s2: 0.0004
  q: 1.0
  s: 1.0
  w_scale: [1, 1, 1, 1, 1, 1]
  add_nominal: false
  excitation_amplitude_Nms: 0.05
  central_differences: false
  weight_bound_Nms: 20.0
  divergence_iterations: 8
  double_stride: false
  output_point: com
