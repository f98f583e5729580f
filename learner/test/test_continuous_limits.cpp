// FeedforwardLimiter: the learned feedforward kept within the actuator limits.
#include <gtest/gtest.h>

#include <cmath>

#include "linear_plant.hpp"
#include "pronk/learner/continuous_limits.hpp"

namespace pronk::learner {
namespace {

/// max_t |u_i(t)| of the profile on a grid 10x finer than the limiter's.
SagittalLimits densePeak(const FilcProblem& p, const Eigen::VectorXd& a) {
  const FeedforwardProfile prof = p.profile(a);
  SagittalLimits pk{};
  for (double t = 0.0; t <= p.duration(); t += 5e-5) {
    const auto u = prof.evaluate(t);
    for (int i = 0; i < kNumSagittalInputs; ++i) pk[i] = std::max(pk[i], std::abs(u[i]));
  }
  return pk;
}

TEST(FeedforwardLimiter, SagittalLimitsAreTwiceTheJointLimits) {
  const SagittalLimits s = sagittalTorqueLimits({23.7, 23.7, 35.55});
  EXPECT_DOUBLE_EQ(s[kHindThigh], 47.4);
  EXPECT_DOUBLE_EQ(s[kHindThigh + 1], 71.1);
  EXPECT_DOUBLE_EQ(s[kFrontThigh], 47.4);
  EXPECT_DOUBLE_EQ(s[kFrontThigh + 1], 71.1);
}

TEST(FeedforwardLimiter, ProjectsOntoTheLimitsAndLeavesFeasibleWeightsAlone) {
  FilcConfig cfg;
  cfg.add_nominal = false;  // only the Gaussians: limits easy to reason about
  const FilcProblem p(test::linearTestPlan(), cfg);
  const SagittalLimits lim{10.0, 20.0, 30.0, 40.0};
  const FeedforwardLimiter limiter(p, lim);
  const double sigma = std::sqrt(cfg.variance_s2);
  const double peak1 = 1.0 / (sigma * std::sqrt(2 * M_PI));  // Gaussian peak per unit weight

  // Small weights (well inside): unchanged, peak reported.
  Eigen::VectorXd a = Eigen::VectorXd::Constant(p.numColumns(), 0.01);
  const Eigen::VectorXd a0 = a;
  EXPECT_EQ(limiter.project(a), 0);
  EXPECT_EQ(a, a0);
  const SagittalLimits pk0 = limiter.peak(a);
  const SagittalLimits dense0 = densePeak(p, a);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(pk0[i], dense0[i], 1e-3 * dense0[i]);

  // Column 1 (hind calf) alone far beyond its limit, with the wrong sign on another input.
  a.setZero();
  a(1) = 3.0 * lim[1] / peak1;
  a(2) = -2.0 * lim[2] / peak1;
  const Eigen::VectorXd before = a;
  EXPECT_GT(limiter.project(a), 0);
  const SagittalLimits pk = densePeak(p, a);
  for (int i = 0; i < 4; ++i) EXPECT_LE(pk[i], lim[i] * (1 + 1e-4)) << i;
  // Active: the projection lands on the limit, with the sign kept.
  EXPECT_NEAR(pk[1], lim[1], 1e-3 * lim[1]);
  EXPECT_NEAR(pk[2], lim[2], 1e-3 * lim[2]);
  EXPECT_GT(a(1), 0.0);
  EXPECT_LT(a(2), 0.0);
  // Euclidean projection: moving further towards the original weights leaves the feasible set.
  Eigen::VectorXd beyond = a + 0.01 * (before - a);
  const SagittalLimits pkb = densePeak(p, beyond);
  EXPECT_GT(std::max(pkb[1] - lim[1], pkb[2] - lim[2]), 0.0);
  // Columns of untouched inputs stay as they were.
  for (int c = 0; c < p.numColumns(); ++c) {
    if (c % 4 == 0 || c % 4 == 3) {
      EXPECT_EQ(a(c), before(c)) << c;
    }
  }
}

TEST(FeedforwardLimiter, NominalAtTheLimitAllowsOnlyReductions) {
  FilcConfig cfg;
  cfg.add_nominal = true;
  const FilcProblem p(test::linearTestPlan(), cfg);
  const SagittalLimits none = densePeak(p, Eigen::VectorXd::Zero(p.numColumns()));
  SagittalLimits lim{};
  for (int i = 0; i < 4; ++i) lim[i] = std::max(1e-3, none[i]);  // nominal peaks at the limit
  const FeedforwardLimiter limiter(p, lim);
  Eigen::VectorXd a = Eigen::VectorXd::Zero(p.numColumns());
  EXPECT_EQ(limiter.project(a), 0);
  a.setConstant(5.0);
  limiter.project(a);
  const SagittalLimits pk = densePeak(p, a);
  for (int i = 0; i < 4; ++i) EXPECT_LE(pk[i], lim[i] * (1 + 1e-3) + 1e-6) << i;
}

TEST(FeedforwardLimiter, RejectsNonPositiveLimits) {
  const FilcProblem p(test::linearTestPlan(), FilcConfig{});
  try {
    FeedforwardLimiter(p, SagittalLimits{1.0, 0.0, 1.0, 1.0});
    FAIL() << "accepted a zero limit";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hind_calf"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pronk::learner
