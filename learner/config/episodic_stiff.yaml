# Episodic fILC for a rigid-leg ("stiff", plan params k = 0) plan, default of pronk-learn for such
# plans: the plant is the sim WITHOUT parallel springs (sim/config/stiff.yaml, as the plan's model,
# precise tolerances), learned torques on top of the plan torques (thesis), whole-body CoM outputs,
# sigma^2 = 0.0002, Q = 10 I, S = I, H re-identified every 3 iterations (measured, docs/learner.md). Thesis keys required; unknown keys rejected.
filc:
  instance_nodes: [75, 100, 150]
  variance_s2: 0.0002
  q: 10.0
  s: 1.0
  w_scale: [1, 1, 1, 1, 1, 1]
  add_nominal: true
  excitation_amplitude_Nms: 0.05
  central_differences: false
  weight_bound_Nms: 20.0
  divergence_iterations: 8
  double_stride: false
  output_point: com
  model_update: fixed
  step_control: none
  reidentify_every: 3
  sim_config: sim/config/stiff.yaml
