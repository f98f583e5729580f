# Episodic fILC, default = the best measured variant (docs/learner.md "Results"): thesis
# method (Gaussian basis, H by excitation, LQ gain) with the outputs of the whole-body centre of
# mass, the Gaussians replacing the plan torques, Q = 10 I, H re-identified every 10 iterations
# (extension, 19 extra episodes each) on the default plant (sim/config/default.yaml: ROS34PW2,
# 2 / 0.5 ms; every 5: final MAE 8.7e-3, monotone; on fast.yaml, ROS2 1 / 0.5 ms, 2.1e-2, docs/sim.md). The thesis-exact
# variant is config/episodic_thesis.yaml. Thesis keys are required; the extension keys
# (model_update ... sim_config) are optional (absent = thesis behaviour); unknown keys are rejected.
filc:
  instance_nodes: [75, 100, 150]     # plan nodes: lowest point, take-off, final apex
  variance_s2: 0.0002                # Gaussian variance sigma^2 (s^2); thesis 0.0004 (measured: 0.0200 vs 0.0168)
  q: 10.0                            # Q = q I (error weight); thesis 1
  s: 1.0                             # S = s I (weight-change penalty)
  w_scale: [1, 1, 1, 1, 1, 1]        # W = diag(s, s, s); episodic: identity
  add_nominal: false                 # false: Gaussians replace the plan torques (true: on top of them, thesis)
  excitation_amplitude_Nms: 0.05     # H identification: alpha = a e_i (N m s)
  central_differences: false         # true: +-a per column (2 mo episodes) instead of d, +a
  weight_bound_Nms: 20.0             # |alpha_i| clamp
  divergence_iterations: 8           # stop when the error grew this many iterations in a row
  double_stride: false               # App. B double stride (use instance_nodes [50,100,150,225,250,300])
  # --- extensions (docs/learner.md "Extensions") ---
  output_point: com                  # plant sagittal state of the whole-body CoM (thesis: trunk_origin here)
  model_update: fixed                # fixed (thesis) | broyden (rank-one secant update every iteration)
  step_control: none                 # none (thesis) | backtrack (reject worse trials, shrink the step)
  step_shrink: 0.5                   # backtrack: step scale factor after a rejected trial
  reidentify_every: 10               # re-identify H at the current weights every N iterations (0 = never)
                                     # (10: 425 episodes; 5: 690. Figures per plant in docs/learner.md)
  reidentify_after_rejections: 0     # backtrack: re-identify at the best weights after N rejections
  sync_touchdown: false              # continuous only
  sim_config: sim/config/default.yaml  # plant: thesis simulation (50 Nm/rad springs), default integrator
