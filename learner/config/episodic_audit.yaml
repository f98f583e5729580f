# Episodic fILC on the loss-model plan (issue 13 goals 2 and 3, docs/energy.md "A planner model
# option"): episodic.yaml plus the power input cost of episodic_efficient.yaml at 6e-5 and H
# re-identified every 3 iterations, for the reference planner/examples/elastic_audit_plan.json
# (planner/config/elastic_audit.yaml, planned CoT 0.375). Measured (150 iterations,
# sim/config/default.yaml, 2 workers): MAE 7.56e-3, CoT 0.520 = 1.39x the planned CoT (goal
# 1.5x) and below the thesis' learned 0.765. On the thesis plan (elastic_plan.json, planned
# 0.092) the same keys give MAE 1.51e-2 / CoT 0.709. Keys as episodic.yaml; unknown keys are
# rejected.
filc:
  instance_nodes: [75, 100, 150]     # plan nodes: lowest point, take-off, final apex
  variance_s2: 0.0002                # Gaussian variance sigma^2 (s^2); thesis 0.0004 (measured: 0.0200 vs 0.0168)
  q: 10.0                            # Q = q I (error weight); thesis 1
  s: 1.0                             # S = s I (weight-change penalty)
  input_weight: 6.0e-5               # R = input_weight G_power (1 / W^2 s); 0 = no input cost
  input_cost: power                  # power: integral (u_ff thetadot_plan)^2 dt | torque: integral u_ff^2 dt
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
  reidentify_every: 3                # re-identify H at the current weights every N iterations (0 = never)
  reidentify_after_rejections: 0     # backtrack: re-identify at the best weights after N rejections
  sync_touchdown: false              # continuous only
  sim_config: sim/config/default.yaml  # plant: thesis simulation (50 Nm/rad springs), default integrator
