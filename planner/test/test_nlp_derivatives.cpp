// Exact sparse Jacobian and Hessian of the NLP against central finite
// differences of the NLP's own functions, at a random point of a small grid.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "nlp_fd_check.hpp"
#include "pronk/planner/nlp.hpp"

namespace pronk::planner {
namespace {

using test::randomPoint;

PlannerConfig smallConfig(double k) {
  PlannerConfig c = test::smallGridConfig();
  c.model.k_Nm_per_rad = {k, k, k, k};
  return c;
}

class NlpDerivatives : public ::testing::TestWithParam<double> {};

TEST_P(NlpDerivatives, JacobianMatchesFiniteDifferences) {
  const PronkNlp nlp(smallConfig(GetParam()));
  std::vector<double> v = randomPoint(nlp, 11);
  const int n = nlp.numVariables(), m = nlp.numConstraints();
  std::vector<double> vals(nlp.jacobianRows().size());
  nlp.jacobian(v.data(), vals.data());
  std::vector<double> dense(static_cast<std::size_t>(n) * m, 0.0);
  for (std::size_t k = 0; k < vals.size(); ++k) {
    dense[static_cast<std::size_t>(nlp.jacobianRows()[k]) * n + nlp.jacobianCols()[k]] += vals[k];
  }
  std::vector<double> gp(m), gm(m);
  const double eps = 1e-6;
  double worst = 0.0;
  for (int j = 0; j < n; ++j) {
    const double save = v[j];
    v[j] = save + eps;
    nlp.constraints(v.data(), gp.data());
    v[j] = save - eps;
    nlp.constraints(v.data(), gm.data());
    v[j] = save;
    for (int i = 0; i < m; ++i) {
      const double fd = (gp[i] - gm[i]) / (2 * eps);
      const double err = std::abs(fd - dense[static_cast<std::size_t>(i) * n + j]);
      worst = std::max(worst, err / (1.0 + std::abs(fd)));
    }
  }
  EXPECT_LT(worst, 1e-6);
}

TEST_P(NlpDerivatives, GradientAndHessianMatchFiniteDifferences) {
  const PronkNlp nlp(smallConfig(GetParam()));
  std::vector<double> v = randomPoint(nlp, 5);
  const int n = nlp.numVariables(), m = nlp.numConstraints();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> lambda(m);
  for (double& l : lambda) l = U(rng);
  const double sigma = 0.7;
  // Gradient of the Lagrangian sigma f + lambda^T g from the exact first derivatives.
  auto lagGrad = [&](const std::vector<double>& x) {
    std::vector<double> grad(n);
    nlp.gradient(x.data(), grad.data());
    for (double& g : grad) g *= sigma;
    std::vector<double> vals(nlp.jacobianRows().size());
    nlp.jacobian(x.data(), vals.data());
    for (std::size_t k = 0; k < vals.size(); ++k) {
      grad[nlp.jacobianCols()[k]] += lambda[nlp.jacobianRows()[k]] * vals[k];
    }
    return grad;
  };
  // Gradient vs FD of the objective.
  {
    std::vector<double> grad(n);
    nlp.gradient(v.data(), grad.data());
    const double eps = 1e-7;
    for (int j = 0; j < n; ++j) {
      std::vector<double> a = v, b = v;
      a[j] += eps;
      b[j] -= eps;
      const double fd = (nlp.objective(a.data()) - nlp.objective(b.data())) / (2 * eps);
      ASSERT_NEAR(grad[j], fd, 1e-6 * (1.0 + std::abs(fd))) << "variable " << j;
    }
  }
  const test::SparseHessian H = test::exactHessian(nlp, v.data(), sigma, lambda.data());
  const test::FdComparison fd = test::compareWithCentralDifferences(H, v, 1e-6, 1e-3, lagGrad);
  EXPECT_LT(fd.worst_relative, 1e-5);
  EXPECT_GT(fd.nonzero, 100);
}

// solver.derivatives: lifted (stance kinematics in 4 variables, chain rule) gives the direct
// pass's Jacobian and Hessian to rounding.
TEST_P(NlpDerivatives, LiftedKinematicsMatchDirect) {
  PlannerConfig direct = smallConfig(GetParam()), lifted = direct;
  lifted.solver.derivatives = "lifted";
  const PronkNlp a(direct), b(lifted);
  const std::vector<double> v = randomPoint(a, 7);
  std::vector<double> lambda(a.numConstraints());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (double& l : lambda) l = U(rng);
  std::vector<double> ja(a.jacobianRows().size()), jb(ja.size());
  a.jacobian(v.data(), ja.data());
  b.jacobian(v.data(), jb.data());
  std::vector<double> ha(a.hessianRows().size()), hb(ha.size());
  a.hessian(v.data(), 0.7, lambda.data(), ha.data());
  b.hessian(v.data(), 0.7, lambda.data(), hb.data());
  double worst = 0.0;
  for (std::size_t k = 0; k < ja.size(); ++k) {
    worst = std::max(worst, std::abs(ja[k] - jb[k]) / (1.0 + std::abs(ja[k])));
  }
  for (std::size_t k = 0; k < ha.size(); ++k) {
    worst = std::max(worst, std::abs(ha[k] - hb[k]) / (1.0 + std::abs(ha[k])));
  }
  EXPECT_LT(worst, 1e-10);
}

INSTANTIATE_TEST_SUITE_P(StiffAndElastic, NlpDerivatives, ::testing::Values(0.0, 100.0));

}  // namespace
}  // namespace pronk::planner
