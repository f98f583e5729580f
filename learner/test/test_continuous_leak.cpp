// Continuous-learning extensions on a static linear stride map Y = d + H alpha (exact algebra):
// the leaky update (weight_leak) and the clipped profile without the plan torques.
#include <gtest/gtest.h>

#include <cmath>

#include "linear_plant.hpp"
#include "pronk/learner/continuous_limits.hpp"
#include "pronk/learner/learning.hpp"

namespace pronk::learner {
namespace {

/// Stride map Y = d + H alpha, alpha read back from the profile's Gaussian weights.
class LinearStridePlant final : public ContinuousPlant {
 public:
  LinearStridePlant(Eigen::MatrixXd H, Eigen::VectorXd d) : H_(std::move(H)), d_(std::move(d)) {}
  void resetStanding() override {}
  void resetTo(const SagittalState&) override {}
  StrideResult runStride(const StrideSpec& spec) override {
    Eigen::VectorXd a(static_cast<Eigen::Index>(spec.profile.weights.size()));
    for (Eigen::Index i = 0; i < a.size(); ++i)
      a(i) = spec.profile.weights[static_cast<std::size_t>(i)];
    const Eigen::VectorXd Y = d_ + H_ * a;
    StrideResult r;
    for (Eigen::Index k = 0; k < Y.size() / kNumOutputs; ++k) {
      SagittalState s{};
      for (int j = 0; j < kNumOutputs; ++j) s[static_cast<std::size_t>(j)] = Y(kNumOutputs * k + j);
      r.outputs.push_back(s);
    }
    r.final_state = r.outputs.back();
    r.duration_s = spec.min_end_s;
    return r;
  }

 private:
  Eigen::MatrixXd H_;
  Eigen::VectorXd d_;
};

struct LinearSetup {
  FilcConfig cfg;
  Plan plan = test::linearTestPlan();
  Eigen::MatrixXd H;
  Eigen::VectorXd d;
  LinearSetup() {
    cfg.add_nominal = false;
    cfg.q = 1.0;
    cfg.weight_bound = 1e6;
    cfg.divergence_iterations = 1000;
    const int n = kNumOutputs * static_cast<int>(cfg.instance_nodes.size());
    // A well-conditioned H (diagonally dominant) and an offset.
    H = Eigen::MatrixXd::Identity(n, n) * 2.0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) H(i, j) += 0.1 * std::sin(1.0 + i + 3.0 * j);
    d = Eigen::VectorXd::LinSpaced(n, -0.3, 0.4);
  }
  LiftedModel model(const FilcProblem& problem) const {
    LiftedModel m;
    m.H = H;
    m.d = d;
    m.variance_s2 = cfg.variance_s2;
    m.instance_nodes = problem.nodes();
    return m;
  }
  ContinuousOutcome run(int strides) const {
    const FilcProblem problem(plan, cfg);
    const LiftedModel m = model(problem);
    LinearStridePlant plant(H, d);
    ContinuousOptions opt;
    opt.iterations = strides;
    opt.record_trajectory = false;
    return runContinuous(problem, m, plant, opt);
  }
};

TEST(ContinuousLeak, WithoutLeakTheWeightsReachTheExactSolution) {
  const LinearSetup s;
  const ContinuousOutcome out = s.run(200);
  ASSERT_EQ(out.falls, 0);
  EXPECT_LT(out.history.back().mae, 1e-9);
}

TEST(ContinuousLeak, LeakConvergesToTheLeakyFixedPointWithSmallerWeights) {
  LinearSetup s;
  s.cfg.weight_leak = 0.2;
  const FilcProblem problem(s.plan, s.cfg);
  const LiftedModel m = s.model(problem);
  const Eigen::MatrixXd L = learningGain(problem, m);
  Eigen::VectorXd ybar = problem.reference();
  for (int k = 0; k < problem.numInstances(); ++k)
    ybar(kNumOutputs * k) -= problem.initialState()[0];
  const Eigen::MatrixXd LW = L * problem.wDiagonal().asDiagonal();
  const int n = problem.numColumns();
  // alpha* = (lambda I + L W H)^-1 L W (ybar - d)
  const Eigen::VectorXd fixed =
      (0.2 * Eigen::MatrixXd::Identity(n, n) + LW * s.H).lu().solve(LW * (ybar - s.d));
  const Eigen::VectorXd exact = s.H.lu().solve(ybar - s.d);
  const ContinuousOutcome out = s.run(300);
  ASSERT_EQ(out.falls, 0);
  EXPECT_LT((out.final_weights - fixed).norm(), 1e-8 * fixed.norm());
  EXPECT_LT(fixed.norm(), exact.norm());    // the leak shrinks the weights...
  EXPECT_GT(out.history.back().mae, 1e-3);  // ...and leaves an error behind
}

TEST(ContinuousLeak, ConfigRejectsALeakOutsideTheUnitInterval) {
  FilcConfig c;
  c.weight_leak = 1.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c.weight_leak = -0.1;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(FeedforwardLimiter, ClipsAProfileWithoutPlanTorques) {
  FilcConfig cfg;
  cfg.add_nominal = false;
  const FilcProblem p(test::linearTestPlan(), cfg);
  const SagittalLimits lim{10.0, 20.0, 30.0, 40.0};
  const FeedforwardLimiter limiter(p, lim);
  const double peak1 = 1.0 / (std::sqrt(cfg.variance_s2) * std::sqrt(2 * M_PI));
  Eigen::VectorXd a = Eigen::VectorXd::Zero(p.numColumns());
  a(1) = 3.0 * lim[1] / peak1;  // hind calf 3x over its limit
  a(0) = 0.2 * lim[0] / peak1;  // hind thigh well inside
  const FeedforwardProfile raw = p.profile(a);
  const FeedforwardProfile clipped = limiter.clipped(a);
  double max_calf = 0.0, max_dev_thigh = 0.0;
  for (double t = 0.0; t < p.duration(); t += 1e-3) {
    const auto u = clipped.evaluate(t);
    max_calf = std::max(max_calf, std::abs(u[1]));
    max_dev_thigh = std::max(max_dev_thigh, std::abs(u[0] - raw.evaluate(t)[0]));
  }
  EXPECT_NEAR(max_calf, lim[1], 1e-9);  // saturated at the limit...
  // ...and the unsaturated input follows the Gaussians up to the ZOH step (plan h / 5).
  EXPECT_LT(max_dev_thigh, 0.05 * lim[0]);
  EXPECT_GT(limiter.peak(a)[1], 2.0 * lim[1]);
}

}  // namespace
}  // namespace pronk::learner
