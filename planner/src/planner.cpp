#include "pronk/planner/planner.hpp"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <stdexcept>
#include <vector>

#include "pronk/planner/nlp.hpp"

namespace pronk::planner {
namespace {

using Clock = std::chrono::steady_clock;

// Primal-dual warm start (measured on elastic 13 -> 14 deg, docs/planner.md): push and
// mu_init 1e-6 gave 15 iterations; pushes of 1e-9 or 1e-3 gave 30 / 26.
constexpr double kWarmPush = 1e-6;
constexpr double kWarmMuInit = 1e-6;

class ScopedTimer {
 public:
  explicit ScopedTimer(double& acc) : acc_(acc), t0_(Clock::now()) {}
  ~ScopedTimer() { acc_ += std::chrono::duration<double>(Clock::now() - t0_).count(); }

 private:
  double& acc_;
  Clock::time_point t0_;
};

class IpoptAdapter : public Ipopt::TNLP {
 public:
  IpoptAdapter(const PronkNlp& nlp, std::vector<double> x0, const SolverState* duals,
               SolveTiming& timing, SolverState& out)
      : nlp_(nlp), x0_(std::move(x0)), duals_(duals), timing_(timing), out_(out) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = nlp_.numVariables();
    m = nlp_.numConstraints();
    nnz_jac = static_cast<Ipopt::Index>(nlp_.jacobianRows().size());
    nnz_h = static_cast<Ipopt::Index>(nlp_.hessianRows().size());
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    std::vector<double> a, b, c, d;
    nlp_.bounds(a, b, c, d);
    std::copy(a.begin(), a.end(), xl);
    std::copy(b.begin(), b.end(), xu);
    std::copy(c.begin(), c.end(), gl);
    std::copy(d.begin(), d.end(), gu);
    return true;
  }

  bool get_starting_point(Ipopt::Index, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index, bool init_lambda,
                          Ipopt::Number* lambda) override {
    if ((init_z || init_lambda) && duals_ == nullptr) return false;
    if (init_x) std::copy(x0_.begin(), x0_.end(), x);
    if (init_z) {
      std::copy(duals_->z_L.begin(), duals_->z_L.end(), z_L);
      std::copy(duals_->z_U.begin(), duals_->z_U.end(), z_U);
    }
    if (init_lambda) std::copy(duals_->lambda.begin(), duals_->lambda.end(), lambda);
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    ScopedTimer t(timing_.eval_f_s);
    f = nlp_.objective(x);
    return std::isfinite(f);
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    ScopedTimer t(timing_.eval_f_s);
    nlp_.gradient(x, g);
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m,
              Ipopt::Number* g) override {
    ScopedTimer t(timing_.eval_g_s);
    nlp_.constraints(x, g);
    for (Ipopt::Index j = 0; j < m; ++j) {
      if (!std::isfinite(g[j])) return false;  // e.g. leg out of reach: Ipopt backtracks
    }
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index nele,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    ScopedTimer t(timing_.eval_jac_s);
    if (values == nullptr) {
      std::copy(nlp_.jacobianRows().begin(), nlp_.jacobianRows().end(), iRow);
      std::copy(nlp_.jacobianCols().begin(), nlp_.jacobianCols().end(), jCol);
      return true;
    }
    nlp_.jacobian(x, values);
    for (Ipopt::Index k = 0; k < nele; ++k) {
      if (!std::isfinite(values[k])) return false;
    }
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index nele, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override {
    ScopedTimer t(timing_.eval_hess_s);
    if (values == nullptr) {
      std::copy(nlp_.hessianRows().begin(), nlp_.hessianRows().end(), iRow);
      std::copy(nlp_.hessianCols().begin(), nlp_.hessianCols().end(), jCol);
      return true;
    }
    ++timing_.n_eval_hess;
    nlp_.hessian(x, obj_factor, lambda, values);
    for (Ipopt::Index k = 0; k < nele; ++k) {
      if (!std::isfinite(values[k])) return false;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    out_.x.assign(x, x + n);
    out_.z_L.assign(z_L, z_L + n);
    out_.z_U.assign(z_U, z_U + n);
    out_.lambda.assign(lambda, lambda + m);
  }

 private:
  const PronkNlp& nlp_;
  std::vector<double> x0_;
  const SolverState* duals_;
  SolveTiming& timing_;
  SolverState& out_;
};

std::string statusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "converged";
    case Ipopt::Solved_To_Acceptable_Level:
      return "acceptable_only";
    case Ipopt::Infeasible_Problem_Detected:
      return "infeasible";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "max_iterations";
    case Ipopt::Restoration_Failed:
      return "restoration_failed";
    case Ipopt::Error_In_Step_Computation:
      return "step_error";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "max_cpu_time";
    case Ipopt::Diverging_Iterates:
      return "diverging";
    case Ipopt::Invalid_Number_Detected:
      return "invalid_number";
    default:
      return "ipopt_error_" + std::to_string(static_cast<int>(s));
  }
}

}  // namespace

SolveResult solveOnce(const PlannerConfig& config, const Plan* warm,
                      const SolverState* state = nullptr) {
  const PronkNlp nlp(config);
  SolveResult result;
  if (state != nullptr && (static_cast<int>(state->x.size()) != nlp.numVariables() ||
                           static_cast<int>(state->lambda.size()) != nlp.numConstraints())) {
    state = nullptr;
  }
  std::vector<double> x0 = state ? nlp.warmPoint(state->x) : nlp.initialGuess(warm);
  Ipopt::SmartPtr<IpoptAdapter> adapter =
      new IpoptAdapter(nlp, std::move(x0), state, result.timing, result.state);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  const SolverConfig& sc = config.solver;
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("print_level", sc.print_level);
  app->Options()->SetStringValue("linear_solver", "mumps");
  app->Options()->SetStringValue("mu_strategy", sc.mu_strategy);
  app->Options()->SetStringValue("hessian_approximation", sc.hessian);
  app->Options()->SetNumericValue("tol", sc.tol);
  app->Options()->SetNumericValue("constr_viol_tol", sc.constr_viol_tol);
  app->Options()->SetIntegerValue("max_iter", sc.max_iter);
  // Ipopt relaxes bounds by 1e-8 * max(1, |bound|) by default, which lets
  // torques at their limit exceed it by ~1e-6; keep the relaxation far below
  // the feasibility tolerance so the reported violation is meaningful.
  app->Options()->SetNumericValue("bound_relax_factor", 1e-10);
  if (state != nullptr) {
    // Primal-dual warm start near a solution: start with a small barrier
    // parameter and barely push the point off its bounds.
    app->Options()->SetStringValue("warm_start_init_point", "yes");
    app->Options()->SetNumericValue("warm_start_bound_push", kWarmPush);
    app->Options()->SetNumericValue("warm_start_bound_frac", kWarmPush);
    app->Options()->SetNumericValue("warm_start_slack_bound_push", kWarmPush);
    app->Options()->SetNumericValue("warm_start_slack_bound_frac", kWarmPush);
    app->Options()->SetNumericValue("warm_start_mult_bound_push", kWarmPush);
    app->Options()->SetNumericValue("mu_init", kWarmMuInit);
  }
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    throw std::runtime_error("Ipopt initialisation failed");
  }
  const auto t0 = Clock::now();
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(adapter);
  result.timing.total_s = std::chrono::duration<double>(Clock::now() - t0).count();
  result.ipopt_status = static_cast<int>(status);

  result.plan.solver.status = statusName(status);
  result.plan.solver.wall_s = result.timing.total_s;
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); IsValid(stats)) {
    result.plan.solver.iterations = stats->IterationCount();
  }
  const std::vector<double>& x = result.state.x;
  if (static_cast<int>(x.size()) == nlp.numVariables()) {
    SolverInfo info = result.plan.solver;
    result.plan = nlp.extractPlan(x.data());
    info.constraint_violation = nlp.constraintViolation(x.data());
    result.plan.solver = info;
    const bool feasible = info.constraint_violation <= sc.feasibility_tol;
    result.success = status == Ipopt::Solve_Succeeded && feasible;
    if (status == Ipopt::Solve_Succeeded && !feasible) result.plan.solver.status = "not_feasible";
  } else {
    result.plan.case_name = config.case_name;
    result.plan.solver.constraint_violation = std::numeric_limits<double>::infinity();
  }
  return result;
}

SolveResult solvePlan(const PlannerConfig& config, const Plan* warm) {
  double wall = 0.0;
  int iterations = 0;
  auto accumulate = [&](SolveResult& next) {
    wall += next.timing.total_s;
    iterations += next.plan.solver.iterations;
    next.plan.solver.wall_s = wall;
    next.plan.solver.iterations = iterations;
    next.timing.total_s = wall;
  };
  const std::array<double, 4> k_ref{100.0, 100.0, 100.0, 100.0};
  if (warm != nullptr) {
    // A warm start that has not converged within kWarmMaxIter iterations
    // rarely converges soon on this non-convex problem: fall back to the
    // documented cold start.
    constexpr int kWarmMaxIter = 250;
    PlannerConfig first = config;
    first.solver.max_iter = std::min(config.solver.max_iter, kWarmMaxIter);
    SolveResult r = solveOnce(first, warm);
    accumulate(r);
    if (r.success) return r;
    SolveResult cold = solvePlan(config, nullptr);
    accumulate(cold);
    return cold;
  }
  if (config.model.k_Nm_per_rad != k_ref) {
    // Springs other than the reference 100 Nm/rad: the cold guess (a
    // spring-mass bounce) suits the reference springs, so go straight to the
    // continuation in the springs: solve with the reference springs from the
    // cold guess, then warm-start the requested case from it with the
    // spring-torque difference added to the motor torques (same trajectory).
    // Measured on the stiff case: ~237 iterations this way; a cold start
    // first wandered for ~1000 iterations (docs/planner.md).
    PlannerConfig helper = config;
    helper.model.k_Nm_per_rad = k_ref;
    SolveResult pre = solveOnce(helper, nullptr);
    accumulate(pre);
    if (pre.success) {
      SolveResult second = solveOnce(config, &pre.plan);
      accumulate(second);
      if (second.success) return second;
    }
    // Continuation failed: plain cold start as the last resort.
  }
  SolveResult r = solveOnce(config, nullptr);
  accumulate(r);
  return r;
}

SolveResult solvePlan(const PlannerConfig& config, const SolveResult& previous) {
  if (previous.state.empty()) return solvePlan(config, &previous.plan);
  constexpr int kWarmMaxIter = 250;
  PlannerConfig first = config;
  first.solver.max_iter = std::min(config.solver.max_iter, kWarmMaxIter);
  SolveResult r = solveOnce(first, nullptr, &previous.state);
  if (r.success) return r;
  SolveResult again = solvePlan(config, &previous.plan);
  again.timing.total_s += r.timing.total_s;
  again.plan.solver.wall_s += r.timing.total_s;
  again.plan.solver.iterations += r.plan.solver.iterations;
  return again;
}

SolveResult solveStep(const PlannerConfig& config, const SolveResult& previous, int max_iter) {
  PlannerConfig capped = config;
  capped.solver.max_iter = std::min(config.solver.max_iter, max_iter);
  if (previous.state.empty()) return solveOnce(capped, &previous.plan);
  return solveOnce(capped, nullptr, &previous.state);
}

std::vector<SolveResult> solveSweep(const PlannerConfig& base, const std::vector<double>& theta_rad,
                                    const std::vector<int>& seeds,
                                    void (*on_solve)(const SweepSolve&, void*), void* user) {
  const int n = static_cast<int>(theta_rad.size());
  std::vector<SolveResult> best(n);
  std::vector<char> have(n, 0);
  auto config = [&](int i) {
    PlannerConfig c = base;
    c.model.theta_virt_rad = theta_rad[i];
    return c;
  };
  // Accept r at i if it converged and is lower than the best there by a relative margin:
  // continuing a chain for a 0.01 % gain costs iterations and does not change Fig. 4.
  constexpr double kImproveMargin = 1e-3;
  auto offer = [&](int i, SolveResult&& r, bool cold) {
    const bool better =
        r.success && (!have[i] || r.plan.cot < best[i].plan.cot * (1.0 - kImproveMargin));
    if (on_solve) on_solve(SweepSolve{i, &r, better, cold}, user);
    if (better) {
      best[i] = std::move(r);
      have[i] = 1;
    } else if (!have[i] && !best[i].success) {
      best[i] = std::move(r);  // keep the failure for the report
    }
    return better;
  };
  std::vector<std::pair<int, int>> work;  // (index whose best is to be propagated, direction)
  for (int s : seeds) {
    if (s < 0 || s >= n) throw std::invalid_argument("solveSweep: seed index out of range");
    if (offer(s, solvePlan(config(s)), true)) {
      work.push_back({s, -1});
      work.push_back({s, +1});
    }
    // Propagate before the next seed: later seeds then only solve where they are needed.
    while (!work.empty()) {
      const auto [i, dir] = work.back();
      work.pop_back();
      const int j = i + dir;
      if (j < 0 || j >= n || !have[i]) continue;
      const SolveResult from = best[i];
      if (offer(j, solvePlan(config(j), from), false)) work.push_back({j, dir});
    }
  }
  // Angles no seed or chain reached (every attempt failed): one cold try each.
  for (int i = 0; i < n; ++i) {
    if (!have[i] && best[i].plan.solver.iterations == 0) offer(i, solvePlan(config(i)), true);
  }
  return best;
}

}  // namespace pronk::planner
