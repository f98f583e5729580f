// The pronking-stride NLP (thesis Eq. 13) in a solver-independent form:
// variables, bounds, objective, constraints and their exact sparse first and
// second derivatives. The Ipopt adapter in planner.cpp wraps this class; the
// tests compare its derivatives with finite differences.
//
// Variables (in this order):
//   x_n   n = 0..N        6 states per node
//   u_n   n = 0..N-1      4 motor torques (fixed to 0 on flight intervals)
//   h                     time step (s)
//   p                     virtual foot x (m), p = x_{n_td} + l_virt sin(theta_virt)
//   w+_{k,i}, w-_{k,i}    power split, k = 0..n_to-n_td-1, i = 0..3, >= 0
// Constraints:
//   F(x_n, u_n, h, p) - x_{n+1} = 0       n = 0..N-1 (RK4; stance for n_td <= n < n_to)
//   x_N[j] - x_0[j] = 0                   j = z, pitch, xd, zd, pitch_rate
//   z_{n_td} - l_virt cos(theta_virt) = 0 (touchdown, Eq. 11)
//   |(x_{n_to} - p, z_{n_to})| - l_virt = 0 (take-off from the virtual foot, Eq. 12)
//   p - x_{n_td} - l_virt sin(theta_virt) = 0
//   w+ - w- - tau_i thetadot_i(x_n) = 0   stance nodes n = n_td + k
// Objective: CoT = h sum (w+ + w-) / (m g x_N[x]).
#pragma once

#include <Eigen/Core>

#include <memory>
#include <vector>

#include "pronk/common/plan.hpp"
#include "pronk/planner/config.hpp"
#include "pronk/planner/contact.hpp"
#include "pronk/planner/losses.hpp"

namespace pronk::planner {

class PronkNlp {
 public:
  explicit PronkNlp(const PlannerConfig& config);

  int numVariables() const { return num_vars_; }
  int numConstraints() const { return num_cons_; }
  int N() const { return N_; }

  int ix(int node, int i) const { return 6 * node + i; }
  int iu(int node, int j) const { return 6 * (N_ + 1) + 4 * node + j; }
  int ih() const { return 6 * (N_ + 1) + 4 * N_; }
  int ip() const { return ih() + 1; }
  /// sign 0: w+, sign 1: w-.
  int iw(int k, int i, int sign) const { return ip() + 1 + 8 * k + 2 * i + sign; }
  bool isStanceInterval(int n) const { return n >= n_td_ && n < n_to_; }

  void bounds(std::vector<double>& xl, std::vector<double>& xu, std::vector<double>& gl,
              std::vector<double>& gu) const;
  /// Documented initial guess (docs/planner.md) or, with `warm`, a previous plan.
  std::vector<double> initialGuess(const Plan* warm = nullptr) const;
  /// A previous solution `x` of an NLP with the same layout, adapted to this
  /// one's theta_virt: the virtual foot moved with the touchdown angle.
  std::vector<double> warmPoint(const std::vector<double>& x) const;

  double objective(const double* v) const;
  void gradient(const double* v, double* grad) const;
  void constraints(const double* v, double* g) const;

  const std::vector<int>& jacobianRows() const { return jac_rows_; }
  const std::vector<int>& jacobianCols() const { return jac_cols_; }
  void jacobian(const double* v, double* values) const;

  /// Lower triangle (row >= col) of obj_factor * d2f + sum lambda_j d2g_j.
  /// jacobian() and hessian() share one second-order AD pass over the stance
  /// and power blocks, cached for the last v (compared by value), so these
  /// const methods are not thread-safe on one object.
  const std::vector<int>& hessianRows() const { return hess_rows_; }
  const std::vector<int>& hessianCols() const { return hess_cols_; }
  void hessian(const double* v, double obj_factor, const double* lambda, double* values) const;

  /// Max violation of constraints and variable bounds.
  double constraintViolation(const double* v) const;
  /// Builds the plan.json content (solver info left for the caller).
  Plan extractPlan(const double* v) const;
  /// The loss model's terms (config losses:, pronk/planner/losses.hpp); all 0 when it is off.
  LossBreakdown lossBreakdown(const double* v) const { return losses_->breakdown(v); }

 private:
  int addHessianSlot(int r, int c);

  PlannerConfig cfg_;
  int N_, n_td_, n_to_, n_stance_;
  int num_vars_, num_cons_;
  int row_per_, row_td_, row_to_, row_foot_, row_pow_;
  std::vector<int> jac_rows_, jac_cols_;
  std::vector<int> hess_rows_, hess_cols_;
  std::vector<int> hess_slots_;  // contribution order -> unique entry
  std::vector<int> obj_slots_;
  std::shared_ptr<const LossTerms> losses_;   // objective option; off = the thesis objective
  std::shared_ptr<const FrictionCone> cone_;  // constraint option (rows from row_cone_); off: none
  int row_cone_ = 0;

  /// Fills the block cache below for v unless it already holds v.
  void evaluateBlocks(const double* v) const;
  mutable std::vector<double> cache_v_;
  mutable std::vector<double> stance_jac_;   // per stance interval 6 x 12, row-major
  mutable std::vector<double> stance_hess_;  // per stance interval 6 x 78 (packed lower)
  mutable std::vector<double> power_jac_;    // per stance node 4 x 11
  mutable std::vector<double> power_hess_;   // per stance node 4 x 66
};

}  // namespace pronk::planner
