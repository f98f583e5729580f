# Episodic fILC with the Gaussians REPLACING the plan torques (add_nominal false): the variant
# that converges monotonically on the elastic plan here (docs/learner.md). Every key is required.
filc:
  instance_nodes: [75, 100, 150]     # plan nodes: lowest point, take-off, final apex
  variance_s2: 0.0004                # Gaussian variance sigma^2 (s^2)
  q: 1.0                             # Q = q I (error weight)
  s: 1.0                             # S = s I (weight-change penalty)
  w_scale: [1, 1, 1, 1, 1, 1]        # W = diag(s, s, s); episodic: identity
  add_nominal: false                 # Gaussians replace the plan torques
  excitation_amplitude_Nms: 0.05     # H identification: alpha = a e_i (N m s)
  central_differences: false         # true: +-a per column (2 mo episodes) instead of d, +a
  weight_bound_Nms: 20.0             # |alpha_i| clamp
  divergence_iterations: 8           # stop when the error grew this many iterations in a row
  double_stride: false               # App. B double stride (use instance_nodes [50,100,150,225,250,300])
