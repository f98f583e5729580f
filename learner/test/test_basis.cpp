// Basis layout (thesis Eq. 26-27) as built by FilcProblem.
#include <gtest/gtest.h>

#include <cmath>

#include "linear_plant.hpp"
#include "pronk/learner/filc.hpp"

namespace pronk::learner {
namespace {

TEST(Basis, MeansEvenlySpacedFromTouchdownToTakeoff) {
  const Plan plan = test::linearTestPlan();
  FilcProblem p(plan, FilcConfig{});
  const auto prof = p.profile(Eigen::VectorXd::Zero(p.numColumns()));
  ASSERT_EQ(p.numColumns(), 18);
  ASSERT_EQ(prof.means_s.size(), 18u);
  EXPECT_DOUBLE_EQ(prof.means_s.front(), plan.touchdownTime());
  EXPECT_DOUBLE_EQ(prof.means_s.back(), plan.takeoffTime());
  const double step = (plan.takeoffTime() - plan.touchdownTime()) / 17.0;
  for (std::size_t i = 1; i < prof.means_s.size(); ++i) {
    EXPECT_NEAR(prof.means_s[i] - prof.means_s[i - 1], step, 1e-12);
  }
  EXPECT_DOUBLE_EQ(prof.variance_s2, 4e-4);
  EXPECT_EQ(p.outputTimes(), (std::vector<double>{plan.t[75], plan.t[100], plan.t[150]}));
}

TEST(Basis, EachColumnDrivesInputIModFourOnly) {
  const Plan plan = test::linearTestPlan();
  FilcConfig cfg;
  cfg.add_nominal = false;
  FilcProblem p(plan, cfg);
  const double sigma = std::sqrt(cfg.variance_s2);
  const double peak = 1.0 / (sigma * std::sqrt(2 * M_PI));
  for (int i = 0; i < p.numColumns(); ++i) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(p.numColumns());
    a(i) = 2.0;
    const auto prof = p.profile(a);
    const auto u = prof.evaluate(prof.means_s[static_cast<std::size_t>(i)]);
    for (int k = 0; k < 4; ++k) {
      if (k == i % 4) {
        EXPECT_NEAR(u[static_cast<std::size_t>(k)], 2.0 * peak, 1e-9) << "column " << i;
      } else {
        EXPECT_EQ(u[static_cast<std::size_t>(k)], 0.0)
            << "column " << i << " leaks into input " << k;
      }
    }
  }
}

TEST(Basis, ZeroOutsideStanceAndNormalised) {
  const Plan plan = test::linearTestPlan();
  FilcConfig cfg;
  cfg.add_nominal = false;
  FilcProblem p(plan, cfg);
  Eigen::VectorXd a = Eigen::VectorXd::Ones(p.numColumns());
  const auto prof = p.profile(a);
  for (double t :
       {0.0, 0.2, plan.touchdownTime() - 1e-6, plan.takeoffTime() + 1e-6, 1.2, plan.strideTime()}) {
    const auto u = prof.evaluate(t);
    for (double v : u) EXPECT_EQ(v, 0.0) << "t = " << t;
  }
  // A column whose mean is far (> 5 sigma) from the window edges has unit area.
  const int mid = p.numColumns() / 2;
  double area = 0.0;
  const int n = 20000;
  const double a0 = plan.touchdownTime(), a1 = plan.takeoffTime(), h = (a1 - a0) / n;
  for (int k = 0; k <= n; ++k) {
    const double w = (k == 0 || k == n) ? 0.5 : 1.0;
    area += w * h * prof.basis(mid, a0 + k * h);
  }
  EXPECT_NEAR(area, 1.0, 1e-6);
}

TEST(Basis, NominalTorquesAddedOrReplaced) {
  const Plan plan = test::linearTestPlan();
  FilcConfig cfg;
  FilcProblem add(plan, cfg);
  cfg.add_nominal = false;
  FilcProblem rep(plan, cfg);
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(add.numColumns());
  const double t = plan.t[20] + 0.5 * plan.h;
  EXPECT_EQ(add.profile(z).evaluate(t), plan.u[20]);
  EXPECT_EQ(rep.profile(z).evaluate(t), (SagittalInput{0, 0, 0, 0}));
  EXPECT_EQ(rep.openLoopProfile().evaluate(t), plan.u[20]);
}

TEST(Basis, ShiftProfileMovesTimeOrigin) {
  const Plan plan = test::linearTestPlan();
  FilcProblem p(plan, FilcConfig{});
  Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(p.numColumns(), -1.0, 1.0);
  const auto prof = p.profile(a);
  const double dt = 37 * plan.h;
  const auto shifted = shiftProfile(prof, dt);
  for (double t : {0.01, 0.2, 0.333, 0.5, 0.71, 0.9}) {
    const auto u0 = prof.evaluate(t + dt);
    const auto u1 = shifted.evaluate(t);
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(u0[static_cast<std::size_t>(k)], u1[static_cast<std::size_t>(k)], 1e-12) << t;
  }
  EXPECT_THROW(shiftProfile(prof, 0.5 * plan.h), std::invalid_argument);
}

TEST(Basis, DoubleStrideReferenceAndMeans) {
  const Plan plan = test::linearTestPlan();
  FilcConfig cfg;
  cfg.double_stride = true;
  cfg.instance_nodes = {50, 100, 150, 225, 250, 300};
  FilcProblem p(plan, cfg);
  EXPECT_EQ(p.numColumns(), 36);
  EXPECT_DOUBLE_EQ(p.duration(), 2 * plan.strideTime());
  const double dx = plan.x[150][0] - plan.x[0][0];
  EXPECT_DOUBLE_EQ(p.reference()(6 * 3 + 0), plan.x[75][0] + dx);  // node 225 = 150 + 75
  EXPECT_DOUBLE_EQ(p.reference()(6 * 3 + 1), plan.x[75][1]);
  const auto prof = p.profile(Eigen::VectorXd::Zero(36));
  EXPECT_DOUBLE_EQ(prof.means_s[18], plan.touchdownTime() + plan.strideTime());
  EXPECT_DOUBLE_EQ(prof.means_s[35], plan.takeoffTime() + plan.strideTime());
}

TEST(Basis, ConfigRejectsBadValues) {
  const Plan plan = test::linearTestPlan();
  FilcConfig cfg;
  cfg.instance_nodes = {75, 200};
  EXPECT_THROW(FilcProblem(plan, cfg), std::invalid_argument);
  cfg = FilcConfig{};
  cfg.variance_s2 = -1;
  EXPECT_THROW(FilcProblem(plan, cfg), std::invalid_argument);
  cfg = FilcConfig{};
  cfg.instance_nodes = {100, 75};
  EXPECT_THROW(FilcProblem(plan, cfg), std::invalid_argument);
}

}  // namespace
}  // namespace pronk::learner
