// Solving the pronking-stride NLP with Ipopt (MUMPS). Ipopt 3.11 + MUMPS is
// not thread-safe: call solvePlan from one thread per process only.
#pragma once

#include <string>
#include <vector>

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

/// Ipopt's primal-dual point at the end of a solve (same NLP layout): a warm
/// start from it skips the barrier's approach phase (docs/planner.md).
struct SolverState {
  std::vector<double> x, z_L, z_U, lambda;
  bool empty() const { return x.empty(); }
};

struct SolveResult {
  bool success = false;  // converged (Ipopt Solve_Succeeded) and feasible
  int ipopt_status = 0;  // Ipopt::ApplicationReturnStatus
  Plan plan;             // filled whenever Ipopt returned a point
  SolveTiming timing;
  SolverState state;  // filled whenever Ipopt returned a point
};

/// Solves one stride. `warm` (optional) is a previous plan used as the
/// primal initial guess (same grid); otherwise the documented cold guess.
SolveResult solvePlan(const PlannerConfig& config, const Plan* warm = nullptr);

/// Warm start from a previous solve's primal-dual point (same grid; theta_virt,
/// springs or bounds may differ). Falls back like solvePlan(config, &plan).
SolveResult solvePlan(const PlannerConfig& config, const SolveResult& previous);

/// One continuation step: the primal-dual warm start of solvePlan(config, previous) capped at
/// `max_iter` iterations and without its fallbacks (the sweep's seeds cover the cold starts).
SolveResult solveStep(const PlannerConfig& config, const SolveResult& previous, int max_iter);

/// Lowest-CoT plans over a grid of theta_virt values (rad): a cold solve at every angle in
/// `seeds` (indices into theta_rad), then from every plan that became the best at its angle a
/// continuation step to each neighbour (primal-dual warm start), kept and continued while it
/// beats the best plan known there. Each chain follows one branch of local minima; the seeds
/// give the branches. Result per angle: the best converged plan, or the last failure.
/// `on_solve` (optional) sees every solve: angle index, result, whether it became the best.
struct SweepSolve {
  int index;
  const SolveResult* result;
  bool improved;
  bool cold;
};
std::vector<SolveResult> solveSweep(const PlannerConfig& base, const std::vector<double>& theta_rad,
                                    const std::vector<int>& seeds,
                                    void (*on_solve)(const SweepSolve&, void*) = nullptr,
                                    void* user = nullptr);

}  // namespace pronk::planner
