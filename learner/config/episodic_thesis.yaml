# Episodic fILC exactly as in the thesis (Sec. VIII-B): learned torques on top of the plan
# torques, Q = S = I, sigma^2 = 0.0004, fixed H, outputs of the trunk origin (what the sim
# reported before the CoM option). Every key is required; unknown keys are rejected.
filc:
  instance_nodes: [75, 100, 150]
  variance_s2: 0.0004
  q: 1.0
  s: 1.0
  w_scale: [1, 1, 1, 1, 1, 1]
  add_nominal: true
  excitation_amplitude_Nms: 0.05
  central_differences: false
  weight_bound_Nms: 20.0
  divergence_iterations: 8
  double_stride: false
  output_point: trunk_origin
  model_update: fixed
  step_control: none
