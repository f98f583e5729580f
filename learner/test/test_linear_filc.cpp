// fILC on a linear plant where it provably converges (thesis Eq. 14-21).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "linear_plant.hpp"
#include "pronk/learner/learning.hpp"

namespace pronk::learner {
namespace {

FilcConfig squareConfig() {
  FilcConfig cfg;
  cfg.instance_nodes = {70, 85, 100};  // inside stance: H (18 x 18) has full rank
  cfg.q = 1.0;
  cfg.s = 1e-9;  // near-Newton step: rho(I - L H) ~ 1e-3 for cond(H) ~ 2e4
  cfg.excitation_amplitude = 0.1;
  cfg.weight_bound = 1e6;
  return cfg;
}

TEST(LinearFilc, ExcitationMatchesAnalyticH) {
  test::LinearPlant plant;
  FilcProblem p(test::linearTestPlan(), squareConfig());
  const LiftedModel m = identifyLiftedModel(p, plant);
  EXPECT_EQ(m.episodes, 19);
  EXPECT_EQ(plant.runs, 19);
  const Eigen::MatrixXd Ha =
      test::analyticH(plant.system(), p.profile(Eigen::VectorXd::Zero(18)), p.outputTimes());
  // RK4 across the window edges (the basis jumps there) costs O(dt) in H.
  EXPECT_LT((m.H - Ha).cwiseAbs().maxCoeff(), 2e-3 * Ha.cwiseAbs().maxCoeff());
  // Linear plant: forward and central differences agree to round-off.
  FilcConfig c = squareConfig();
  c.central_differences = true;
  FilcProblem pc(test::linearTestPlan(), c);
  const LiftedModel mc = identifyLiftedModel(pc, plant);
  EXPECT_EQ(mc.episodes, 37);
  EXPECT_LT((mc.H - m.H).cwiseAbs().maxCoeff(), 1e-9 * m.H.cwiseAbs().maxCoeff());
}

TEST(LinearFilc, ConvergesToMachinePrecisionWhenSquare) {
  test::LinearPlant plant;
  FilcProblem p(test::linearTestPlan(), squareConfig());
  const LiftedModel m = identifyLiftedModel(p, plant);
  EpisodicOptions opt;
  opt.iterations = 40;
  opt.record_final_trajectory = false;
  const EpisodicOutcome out = runEpisodic(p, m, plant, opt);
  ASSERT_EQ(out.status, LearnStatus::kCompleted) << toString(out.status);
  EXPECT_LT(out.convergence.spectral_radius, 1.0);
  const double mae0 = out.history.front().mae;
  const double mae_end = out.history.back().mae;
  EXPECT_GT(mae0, 1e-2);
  EXPECT_LT(mae_end, 1e-11) << "rho = " << out.convergence.spectral_radius;
  // The error contracts at least as fast as rho predicts (identified H is exact here).
  const double rho = out.convergence.spectral_radius;
  for (int j = 1; j < 10; ++j) {
    EXPECT_LE(out.history[static_cast<std::size_t>(j)].mae, mae0 * std::pow(rho, j) * 50.0 + 1e-12)
        << "iteration " << j;
  }
}

TEST(LinearFilc, ThesisGainsConvergeAtPredictedRate) {
  // Q = S = I (thesis, episodic): the weight error evolves as e_{j+1} = (I - L H) e_j,
  // so the MAE ratio over many iterations approaches rho(I - L H) from below.
  test::LinearPlant plant;
  FilcConfig cfg = squareConfig();
  cfg.s = 1.0;
  FilcProblem p(test::linearTestPlan(), cfg);
  const LiftedModel m = identifyLiftedModel(p, plant);
  EpisodicOptions opt;
  opt.iterations = 30;
  opt.record_final_trajectory = false;
  const EpisodicOutcome out = runEpisodic(p, m, plant, opt);
  ASSERT_EQ(out.status, LearnStatus::kCompleted);
  EXPECT_LT(out.history.back().mae, out.history.front().mae);
  const double rho = out.convergence.spectral_radius;
  ASSERT_LT(rho, 1.0);
  const double ratio = out.history[29].mae / out.history[19].mae;
  EXPECT_LE(ratio, std::pow(rho, 10) * 1.5 + 1e-15);
}

TEST(LinearFilc, ReidentificationKeepsLinearConvergence) {
  // On a linear plant the local H equals the global one, so re-identifying
  // around the current weights must not change the result (beyond round-off).
  test::LinearPlant plant;
  FilcProblem p(test::linearTestPlan(), squareConfig());
  const LiftedModel m = identifyLiftedModel(p, plant);
  EpisodicOptions opt;
  opt.iterations = 12;
  opt.record_final_trajectory = false;
  const EpisodicOutcome a = runEpisodic(p, m, plant, opt);
  opt.reidentify_every = 5;
  const int runs_before = plant.runs;
  const EpisodicOutcome b = runEpisodic(p, m, plant, opt);
  EXPECT_EQ(b.reidentifications, 2);
  // Iteration 0 and the iterations after the two re-identifications use their d episodes.
  EXPECT_EQ(b.reused_episodes, 3);
  EXPECT_EQ(plant.runs - runs_before, 12 + 2 * 19 - 3);
  const LiftedModel local = identifyLiftedModel(p, plant, a.final_weights);
  EXPECT_LT((local.H - m.H).cwiseAbs().maxCoeff(), 1e-8 * m.H.cwiseAbs().maxCoeff());
  EXPECT_LT(b.history.back().mae, 1e-10);
}

TEST(LinearFilc, WrongSignModelDivergesAndStops) {
  test::LinearPlant plant;
  FilcConfig cfg = squareConfig();
  cfg.divergence_iterations = 4;
  FilcProblem p(test::linearTestPlan(), cfg);
  LiftedModel m = identifyLiftedModel(p, plant);
  m.H = -m.H;
  EpisodicOptions opt;
  opt.iterations = 100;
  opt.record_final_trajectory = false;
  const EpisodicOutcome out = runEpisodic(p, m, plant, opt);
  EXPECT_EQ(out.status, LearnStatus::kDiverged);
  // The certificate is computed for the (wrong) model, so it cannot see the
  // mismatch: only the divergence stop protects the plant.
  EXPECT_LT(out.convergence.spectral_radius, 1.0);
  EXPECT_LE(out.history.size(), 6u);  // 1 best run + 4 growing runs (+ the stop)
  EXPECT_EQ(out.best_weights, Eigen::VectorXd::Zero(18));
  EXPECT_EQ(out.final_weights, out.best_weights);
  EXPECT_DOUBLE_EQ(out.best_mae, out.history.front().mae);
}

TEST(LinearFilc, NaNOutputsStop) {
  test::LinearPlant plant;
  FilcProblem p(test::linearTestPlan(), squareConfig());
  const LiftedModel m = identifyLiftedModel(p, plant);
  plant.inject_nan = true;
  EpisodicOptions opt;
  opt.reuse_identification_episode = false;  // the plant changed since the identification
  opt.iterations = 10;
  opt.record_final_trajectory = false;
  const EpisodicOutcome out = runEpisodic(p, m, plant, opt);
  EXPECT_EQ(out.status, LearnStatus::kNaN);
  EXPECT_EQ(out.history.size(), 1u);
}

TEST(LinearFilc, ParallelBatchEqualsSerial) {
  test::LinearPlant serial;
  ParallelEpisodicPlant par([] { return std::make_unique<test::LinearPlant>(); }, 2);
  FilcProblem p(test::linearTestPlan(), squareConfig());
  const LiftedModel a = identifyLiftedModel(p, serial);
  const LiftedModel b = identifyLiftedModel(p, par);
  EXPECT_EQ(par.concurrency(), 2);
  EXPECT_EQ(a.H, b.H);
  EXPECT_EQ(a.d, b.d);
}

TEST(LinearFilc, DefaultInstancesWithFlightAreRankDeficientButSRegularises) {
  // Instances {75, 100, 150}: the last one is after the stance window, so its
  // outputs are a fixed linear map of the take-off state and H loses rank; S > 0
  // keeps the iteration convergent (rho < 1) and the error still drops.
  test::LinearPlant plant;
  FilcConfig cfg = squareConfig();
  cfg.instance_nodes = {75, 100, 150};
  cfg.s = 1.0;
  FilcProblem p(test::linearTestPlan(), cfg);
  const LiftedModel m = identifyLiftedModel(p, plant);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(m.H);
  const Eigen::VectorXd sv = svd.singularValues();
  // 6 directions are only O(dt) (exactly 0 in continuous time) (the basis jumps at take-off, RK4
  // smears it).
  EXPECT_LT(sv(12) / sv(0), 1e-4) << sv.transpose();
  EXPECT_GT(sv(11) / sv(0), 1e-4) << sv.transpose();
  EpisodicOptions opt;
  opt.iterations = 20;
  opt.record_final_trajectory = false;
  const EpisodicOutcome out = runEpisodic(p, m, plant, opt);
  EXPECT_LT(out.convergence.spectral_radius, 1.0 + 1e-12);
  EXPECT_LT(out.history.back().mae, out.history.front().mae);
}

}  // namespace
}  // namespace pronk::learner
