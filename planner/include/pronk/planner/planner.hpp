// Solving the pronking-stride NLP with Ipopt (MUMPS). Ipopt 3.11 + MUMPS is
// not thread-safe: call solvePlan from one thread per process only.
#pragma once

#include <string>

#include "pronk/common/plan.hpp"
#include "pronk/planner/config.hpp"

namespace pronk::planner {

struct SolveTiming {
  double total_s = 0.0;      // wall time of OptimizeTNLP
  double eval_f_s = 0.0;     // objective + gradient callbacks
  double eval_g_s = 0.0;     // constraint callbacks
  double eval_jac_s = 0.0;   // Jacobian callbacks
  double eval_hess_s = 0.0;  // Hessian callbacks
  int n_eval_hess = 0;
  double callbacks_s() const { return eval_f_s + eval_g_s + eval_jac_s + eval_hess_s; }
  double ipopt_s() const { return total_s - callbacks_s(); }  // Ipopt + MUMPS
};

struct SolveResult {
  bool success = false;  // converged (Ipopt Solve_Succeeded) and feasible
  int ipopt_status = 0;  // Ipopt::ApplicationReturnStatus
  Plan plan;             // filled whenever Ipopt returned a point
  SolveTiming timing;
};

/// Solves one stride. `warm` (optional) is a previous plan used as the
/// primal initial guess (same grid); otherwise the documented cold guess.
SolveResult solvePlan(const PlannerConfig& config, const Plan* warm = nullptr);

}  // namespace pronk::planner
