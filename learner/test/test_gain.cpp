// Learning gain (Eq. 25) and the convergence certificate (Eq. 21).
#include <gtest/gtest.h>

#include "pronk/learner/filc.hpp"
#include "random_matrix.hpp"

namespace pronk::learner {
namespace {

using test::randomMatrix;

TEST(Gain, MatchesRegularisedLeastSquares) {
  // L E = argmin_d ||E - H d||_Q^2 + ||d||_S^2, solved here as a stacked QR problem.
  const Eigen::MatrixXd H = randomMatrix(18, 18, 7);
  Eigen::VectorXd q(18), s(18);
  for (int i = 0; i < 18; ++i) {
    q(i) = 0.5 + 0.1 * i;
    s(i) = 2.0 - 0.05 * i;
  }
  const Eigen::MatrixXd L = learningGain(H, q, s);
  const Eigen::VectorXd E = randomMatrix(18, 1, 11).col(0);
  Eigen::MatrixXd A(36, 18);
  A << q.cwiseSqrt().asDiagonal() * H, Eigen::MatrixXd(s.cwiseSqrt().asDiagonal());
  Eigen::VectorXd b(36);
  b << q.cwiseSqrt().asDiagonal() * E, Eigen::VectorXd::Zero(18);
  const Eigen::VectorXd d_ls = A.colPivHouseholderQr().solve(b);
  EXPECT_LT((L * E - d_ls).norm(), 1e-10 * d_ls.norm());
}

TEST(Gain, NonSquareHandZeroS) {
  const Eigen::MatrixXd H = randomMatrix(24, 18, 3);
  const Eigen::MatrixXd L = learningGain(H, Eigen::VectorXd::Ones(24), Eigen::VectorXd::Zero(18));
  // With S = 0 and full column rank, L is the left pseudo-inverse: L H = I.
  EXPECT_LT((L * H - Eigen::MatrixXd::Identity(18, 18)).norm(), 1e-10);
  // Rank-deficient H with S = 0 is rejected.
  Eigen::MatrixXd Hd = H;
  Hd.col(3) = Hd.col(4);
  EXPECT_THROW(learningGain(Hd, Eigen::VectorXd::Ones(24), Eigen::VectorXd::Zero(18)),
               std::runtime_error);
}

TEST(Gain, SpectralRadiusMatchesSingularValues) {
  // For Q = q I, S = s I: I - L H = (H^T Q H + S)^-1 S, eigenvalues s / (s + q sigma_i^2).
  const Eigen::MatrixXd H = randomMatrix(18, 18, 5);
  const double q = 0.05, s = 1.0;
  const Eigen::MatrixXd L =
      learningGain(H, Eigen::VectorXd::Constant(18, q), Eigen::VectorXd::Constant(18, s));
  const ConvergenceReport rep = convergenceReport(L, H, Eigen::VectorXd::Ones(18));
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(H);
  const double smin = svd.singularValues().minCoeff();
  EXPECT_NEAR(rep.spectral_radius, s / (s + q * smin * smin), 1e-9);
  EXPECT_TRUE(rep.converges());
  EXPECT_LT(rep.max_singular_value, 1.0);
  // A gain built for -H applied to H diverges.
  const Eigen::MatrixXd Lwrong =
      learningGain(-H, Eigen::VectorXd::Constant(18, q), Eigen::VectorXd::Constant(18, s));
  EXPECT_GT(convergenceReport(Lwrong, H, Eigen::VectorXd::Ones(18)).spectral_radius, 1.0);
}

TEST(Gain, WeightedIterationMatrixUsesW) {
  const Eigen::MatrixXd H = randomMatrix(18, 18, 9);
  const Eigen::MatrixXd L = learningGain(H, Eigen::VectorXd::Ones(18), Eigen::VectorXd::Ones(18));
  Eigen::VectorXd w = Eigen::VectorXd::Ones(18);
  for (int k = 0; k < 3; ++k) w(6 * k) = 0.0;  // x not learned (continuous mode)
  const ConvergenceReport a = convergenceReport(L, H, Eigen::VectorXd::Ones(18));
  const ConvergenceReport b = convergenceReport(L, H, w);
  // Removing outputs from the update leaves directions that are never corrected: rho -> 1.
  EXPECT_LT(a.spectral_radius, 1.0);
  EXPECT_GT(b.spectral_radius, a.spectral_radius);
  EXPECT_NEAR(b.spectral_radius, 1.0, 1e-9);
  EXPECT_EQ(b.unlearned_directions, 3);
  EXPECT_LT(b.learned_radius, 1.0);
  EXPECT_TRUE(b.convergesOnLearnedSubspace());
  EXPECT_FALSE(b.converges());
}

TEST(Updater, ClampsWeightsAndCounts) {
  const Eigen::MatrixXd L = 100.0 * Eigen::MatrixXd::Identity(6, 6);
  FilcUpdater u(L, Eigen::VectorXd::Ones(6), Eigen::VectorXd::Ones(6), 5.0, 3);
  const auto st = u.observe(Eigen::VectorXd::Zero(6));
  EXPECT_EQ(st.clamped, 6);
  EXPECT_EQ(u.clampCount(), 6);
  EXPECT_DOUBLE_EQ(u.weights().maxCoeff(), 5.0);
  EXPECT_DOUBLE_EQ(st.mae, 1.0);
}

TEST(Updater, NaNStopsAndKeepsBest) {
  const Eigen::MatrixXd L = 0.5 * Eigen::MatrixXd::Identity(6, 6);
  FilcUpdater u(L, Eigen::VectorXd::Ones(6), Eigen::VectorXd::Ones(6), 50.0, 3);
  u.observe(Eigen::VectorXd::Zero(6));  // alpha_0 = 0 is best so far; alpha_1 = 0.5
  const Eigen::VectorXd a1 = u.weights();
  u.observe(Eigen::VectorXd::Constant(6, 0.5));  // better: best = alpha_1
  Eigen::VectorXd y = Eigen::VectorXd::Zero(6);
  y(2) = std::nan("");
  const auto st = u.observe(y);
  EXPECT_EQ(st.status, LearnStatus::kNaN);
  EXPECT_EQ(u.status(), LearnStatus::kNaN);
  EXPECT_EQ(u.weights(), a1);
  EXPECT_EQ(u.bestWeights(), a1);
  EXPECT_DOUBLE_EQ(u.bestMae(), 0.5);
}

}  // namespace
}  // namespace pronk::learner
