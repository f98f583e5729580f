# Optimizer outcome attached to a plan, mirror of pronk::SolverInfo.

string status  # converged, infeasible, max_iterations, ...
int32 iterations  # [1]
float64 wall_s  # [s] solver wall time
float64 constraint_violation  # [1] max constraint violation at the solution
