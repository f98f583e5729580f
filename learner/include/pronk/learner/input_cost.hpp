// Extension (issue 13, docs/energy.md "An input cost"): a cost on the size of the learned
// feedforward itself, not only on its change (S). The LQ step of thesis Eq. 25 minimises
//   J(da) = |E - H da|_Q^2 + |da|_S^2
// over the weight change da. With the input cost r integral_stance |u_ff(t)|^2 dt = alpha^T R
// alpha, R = r G (G the Gram matrix of the Gaussian basis on the stance window), the step minimises
//   J(da) = |E - H da|_Q^2 + |da|_S^2 + |alpha + da|_R^2
// whose minimiser is da = A^-1 (H^T Q W E - R alpha), A = H^T Q H + S + R, i.e.
//   alpha_{j+1} = alpha_j + L W E_j - K alpha_j,  L = A^-1 H^T Q,  K = A^-1 R.
// At a fixed point H^T Q W E = R alpha: tracking error is traded for input size. r = 0 gives
// K = 0 and the thesis gain exactly (the same arithmetic, bit for bit).
#pragma once

#include <Eigen/Dense>

#include "pronk/learner/filc.hpp"

namespace pronk::learner {

/// G_ik = integral_{t_td}^{t_to} pi_i(t) pi_k(t) dt (1/s) of the problem's basis: zero unless
/// columns i and k drive the same sagittal input; the closed form of two unit-area Gaussians of
/// variance sigma^2 on the stance window (where the profile evaluates them). alpha^T G alpha =
/// integral of sum_inputs u_ff^2 over stance (N^2 m^2 s) for the learned part of the profile.
Eigen::MatrixXd basisGram(const FilcProblem& problem);

/// Stance joint rates of the plan (sagittal inputs, rad/s) at time t since the profile origin:
/// central differences of Plan::joint_angles on the stance nodes, linear in between.
/// Throws std::invalid_argument if the plan has no stance joint angles.
SagittalInput planJointRates(const Plan& plan, double t);

/// G_power,ik = integral_{t_td}^{t_to} pi_i(t) thetadot_j(t)^2 pi_k(t) dt (rad^2 / s^3) for
/// columns i, k of the same sagittal input j, thetadot the plan's stance joint rates
/// (planJointRates); composite Simpson rule on 2000 intervals. alpha^T G_power alpha = integral
/// of the squared power sum_j (u_ff,j thetadot_j)^2 of the learned part along the planned motion.
Eigen::MatrixXd basisPowerGram(const FilcProblem& problem);

/// The two matrices of the step with an input cost.
struct LqGains {
  Eigen::MatrixXd L;  ///< A^-1 H^T Q
  Eigen::MatrixXd K;  ///< A^-1 R (zero when R = 0)
};

/// L and K for diagonal Q, S and a symmetric positive semi-definite R (H cols x H cols).
/// Throws std::invalid_argument on sizes, std::runtime_error if A is not positive definite.
LqGains learningGains(const Eigen::MatrixXd& H, const Eigen::VectorXd& q_diag,
                      const Eigen::VectorXd& s_diag, const Eigen::MatrixXd& R);

/// The gains of `problem`'s config (Q = q I, S = s I, R = input_weight G or G_power by
/// input_cost) for `model`.
/// With input_weight 0 L equals learningGain(H, q, s) exactly and K is zero.
LqGains learningGains(const FilcProblem& problem, const LiftedModel& model);

/// Iteration matrix I - L W H - K of the step with an input cost (K = 0: I - L W H).
Eigen::MatrixXd iterationMatrix(const LqGains& g, const Eigen::MatrixXd& H,
                                const Eigen::VectorXd& w_diag);

}  // namespace pronk::learner
