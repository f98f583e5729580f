#include "pronk/learner/input_cost.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pronk::learner {

Eigen::MatrixXd basisGram(const FilcProblem& problem) {
  const FeedforwardProfile p = problem.profile(Eigen::VectorXd::Zero(problem.numColumns()));
  const int n = problem.numColumns();
  const double s2 = p.variance_s2;
  const double sigma = std::sqrt(s2);
  const double pi = 3.14159265358979323846;
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n; ++k) {
      if (FeedforwardProfile::inputOfColumn(i) != FeedforwardProfile::inputOfColumn(k)) continue;
      const double mi = p.means_s[static_cast<std::size_t>(i)];
      const double mk = p.means_s[static_cast<std::size_t>(k)];
      // N(t; mi, s2) N(t; mk, s2) = N(mi - mk; 0, 2 s2) N(t; (mi + mk) / 2, s2 / 2).
      const double d = mi - mk;
      const double c = std::exp(-d * d / (4.0 * s2)) / std::sqrt(4.0 * pi * s2);
      const double m = 0.5 * (mi + mk);
      const double window =
          0.5 * (std::erf((p.t_takeoff_s - m) / sigma) - std::erf((p.t_touchdown_s - m) / sigma));
      G(i, k) = c * window;
    }
  }
  return G;
}

SagittalInput planJointRates(const Plan& plan, double t) {
  const auto angles = [&](int n) -> const SagittalInput& {
    if (static_cast<std::size_t>(n) >= plan.joint_angles.size())
      throw std::invalid_argument("plan.joint_angles: the plan has no stance joint angles");
    const auto& a = plan.joint_angles[static_cast<std::size_t>(n)];
    if (!a)
      throw std::invalid_argument("plan.joint_angles: missing on stance node " + std::to_string(n));
    return *a;
  };
  const auto rateAt = [&](int n) {
    const int a = std::max(plan.n_td, n - 1), b = std::min(plan.n_to, n + 1);
    const double dt =
        plan.t.at(static_cast<std::size_t>(b)) - plan.t.at(static_cast<std::size_t>(a));
    SagittalInput r{};
    for (int i = 0; i < kNumSagittalInputs; ++i)
      r[static_cast<std::size_t>(i)] =
          (angles(b)[static_cast<std::size_t>(i)] - angles(a)[static_cast<std::size_t>(i)]) / dt;
    return r;
  };
  // The profile's stance window is the plan's own (t_touchdown_s = plan.t[n_td]).
  const double tp = t;
  int n = plan.n_td;
  while (n + 1 < plan.n_to && plan.t.at(static_cast<std::size_t>(n + 1)) <= tp) ++n;
  const double t0 = plan.t.at(static_cast<std::size_t>(n)),
               t1 = plan.t.at(static_cast<std::size_t>(n + 1));
  const double f = std::clamp((tp - t0) / (t1 - t0), 0.0, 1.0);
  const SagittalInput r0 = rateAt(n), r1 = rateAt(n + 1);
  SagittalInput r{};
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = (1.0 - f) * r0[i] + f * r1[i];
  return r;
}

Eigen::MatrixXd basisPowerGram(const FilcProblem& problem) {
  if (problem.config().double_stride)
    throw std::invalid_argument("input_cost: power is not defined for double_stride");
  const FeedforwardProfile p = problem.profile(Eigen::VectorXd::Zero(problem.numColumns()));
  const int n = problem.numColumns();
  constexpr int kIntervals = 2000;  // even: Simpson
  const double a = p.t_touchdown_s, b = p.t_takeoff_s;
  const double h = (b - a) / kIntervals;
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd g(n);
  for (int k = 0; k <= kIntervals; ++k) {
    const double t = a + k * h;
    const double w = h / 3.0 * (k == 0 || k == kIntervals ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0));
    const SagittalInput r = planJointRates(problem.plan(), t);
    for (int i = 0; i < n; ++i) g(i) = p.basis(i, t);
    for (int i = 0; i < n; ++i) {
      const int ji = FeedforwardProfile::inputOfColumn(i);
      const double rr = r[static_cast<std::size_t>(ji)] * r[static_cast<std::size_t>(ji)];
      for (int m = 0; m < n; ++m)
        if (FeedforwardProfile::inputOfColumn(m) == ji) G(i, m) += w * rr * g(i) * g(m);
    }
  }
  return G;
}

LqGains learningGains(const Eigen::MatrixXd& H, const Eigen::VectorXd& q_diag,
                      const Eigen::VectorXd& s_diag, const Eigen::MatrixXd& R) {
  if (R.rows() != H.cols() || R.cols() != H.cols())
    throw std::invalid_argument("R: must be H cols x H cols");
  if (!R.allFinite()) throw std::invalid_argument("R: not finite");
  LqGains g;
  if (R.isZero(0.0)) {
    // Exactly the thesis gain (same operations), no input cost.
    g.L = learningGain(H, q_diag, s_diag);
    g.K = Eigen::MatrixXd::Zero(H.cols(), H.cols());
    return g;
  }
  if (q_diag.size() != H.rows())
    throw std::invalid_argument("Q: diagonal length must equal H rows");
  if (s_diag.size() != H.cols())
    throw std::invalid_argument("S: diagonal length must equal H cols");
  const Eigen::MatrixXd HtQ = H.transpose() * q_diag.asDiagonal();
  Eigen::MatrixXd A = HtQ * H + R;
  A.diagonal() += s_diag;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) {
    throw std::runtime_error("learningGains: H^T Q H + S + R is not positive definite");
  }
  g.L = ldlt.solve(HtQ);
  g.K = ldlt.solve(R);
  return g;
}

LqGains learningGains(const FilcProblem& problem, const LiftedModel& model) {
  model.checkCompatible(problem);
  const FilcConfig& c = problem.config();
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(problem.numOutputs(), c.q);
  const Eigen::VectorXd s = Eigen::VectorXd::Constant(problem.numColumns(), c.s);
  if (c.input_weight == 0.0) {
    return learningGains(model.H, q, s,
                         Eigen::MatrixXd::Zero(problem.numColumns(), problem.numColumns()));
  }
  const Eigen::MatrixXd G =
      c.input_cost == FilcConfig::InputCost::kPower ? basisPowerGram(problem) : basisGram(problem);
  return learningGains(model.H, q, s, c.input_weight * G);
}

Eigen::MatrixXd iterationMatrix(const LqGains& g, const Eigen::MatrixXd& H,
                                const Eigen::VectorXd& w_diag) {
  const Eigen::Index n = g.L.rows();
  return Eigen::MatrixXd::Identity(n, n) - g.L * w_diag.asDiagonal() * H - g.K;
}

}  // namespace pronk::learner
