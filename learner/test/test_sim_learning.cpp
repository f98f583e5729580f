// fILC against the real full-order plant (pronk::sim): reachable-reference
// learning, thread-parallel identification, continuous stride bookkeeping.
#include <gtest/gtest.h>

#include <cmath>

#include "pronk/learner/learning.hpp"
#include "pronk/learner/sim_plant.hpp"

namespace pronk::learner {
namespace {

sim::SimConfig simConfig() {
  return sim::loadSimConfig(PRONK_SOURCE_DIR "/sim/config/default.yaml");
}

/// An open-loop pronking stride from an apex (150 nodes, push-off torques in
/// stance nodes 50..100), same shape as sim/bench/synthetic.hpp.
Plan pushOffPlan() {
  Plan p;
  p.case_name = "reachable_test";
  p.N = 150;
  p.n_td = 50;
  p.n_to = 100;
  p.h = 0.4 / 150;
  p.params.k_Nm_per_rad = {100, 100, 100, 100};
  p.params.theta0_rad = {M_PI / 4, -M_PI / 2, M_PI / 4, -M_PI / 2};
  for (int k = 0; k <= p.N; ++k) {
    p.t.push_back(k * p.h);
    p.x.push_back({0.0, 0.36, 0.0, 0.4, 0.0, 0.0});
  }
  for (int k = 0; k < p.N; ++k) {
    const bool stance = k >= p.n_td && k < p.n_to;
    p.u.push_back(stance ? SagittalInput{-6.0, 14.0, -6.0, 14.0} : SagittalInput{0, 0, 0, 0});
  }
  return p;
}

/// Makes the plan's reference the sim's own response to the plan torques, then
/// perturbs the plan torques: the reference is reachable by the full-order
/// plant, the open loop is not on it, and fILC has to find the difference.
Plan reachablePlan(sim::Simulator& sim) {
  Plan p = pushOffPlan();
  sim::EpisodeRequest req;
  req.initial = p.x[0];
  req.feedforward.nominal_dt_s = p.h;
  req.feedforward.nominal_Nm.assign(p.u.begin(), p.u.end());
  req.duration_s = p.t.back();
  req.output_times_s = p.t;
  req.sample_rate_hz = 0.0;
  const sim::EpisodeResult r = sim.run(req);
  EXPECT_EQ(r.status, sim::Status::kOk) << r.reason;
  EXPECT_EQ(r.outputs.size(), p.t.size());
  p.x = r.outputs;
  for (auto& u : p.u)
    for (double& v : u) v *= 0.85;
  return p;
}

TEST(SimLearning, ReachableReferenceIsLearned) {
  const sim::SimConfig cfg = simConfig();
  SimEpisodicPlant plant(cfg);
  const Plan plan = reachablePlan(plant.simulator());
  FilcConfig fc;  // thesis episodic: Q = S = I, sigma^2 = 4e-4, instances {75, 100, 150}
  const FilcProblem problem(plan, fc);
  const LiftedModel model = identifyLiftedModel(problem, plant);
  const PlantResult ol = runOpenLoop(problem, plant, false);
  ASSERT_EQ(ol.outputs.size(), 3u);
  const double mae_ol = meanAbsoluteError(problem.reference() - problem.stack(ol.outputs));
  EXPECT_GT(mae_ol, 1e-2);
  EpisodicOptions opt;
  opt.iterations = 40;
  opt.record_final_trajectory = false;
  const EpisodicOutcome out = runEpisodic(problem, model, plant, opt);
  ASSERT_EQ(out.status, LearnStatus::kCompleted) << toString(out.status);
  EXPECT_LT(out.convergence.spectral_radius, 1.0);
  EXPECT_DOUBLE_EQ(out.history.front().mae, mae_ol);  // alpha_0 = 0 is the open loop
  EXPECT_LT(out.history.back().mae, 0.3 * mae_ol) << "open loop " << mae_ol;
}

TEST(SimLearning, ParallelIdentificationIsBitIdentical) {
  const sim::SimConfig cfg = simConfig();
  SimEpisodicPlant serial(cfg);
  auto par = makeSimEpisodicPlant(cfg, 2);
  const FilcProblem problem(pushOffPlan(), FilcConfig{});
  const LiftedModel a = identifyLiftedModel(problem, serial);
  const LiftedModel b = identifyLiftedModel(problem, *par);
  EXPECT_EQ(a.H, b.H);
  EXPECT_EQ(a.d, b.d);
  // The excitation moves the outputs: H is not zero and every column acts.
  for (int i = 0; i < a.H.cols(); ++i) EXPECT_GT(a.H.col(i).norm(), 0.0) << "column " << i;
}

TEST(SimLearning, ContinuousStridesChainAndEndNearApex) {
  const sim::SimConfig cfg = simConfig();
  SimContinuousPlant plant(cfg);
  const Plan plan = pushOffPlan();
  FilcConfig fc;
  fc.variance_s2 = 1e-3;
  const FilcProblem problem(plan, fc);
  plant.resetTo(problem.initialState());
  StrideSpec spec;
  spec.profile = problem.profile(Eigen::VectorXd::Zero(problem.numColumns()));
  spec.output_times_s = problem.outputTimes();
  spec.min_end_s = plan.takeoffTime();
  spec.max_end_s = 1.5 * plan.strideTime();
  spec.record_trajectory = true;
  const StrideResult s1 = plant.runStride(spec);
  ASSERT_TRUE(s1.ok) << s1.status;
  const StrideResult s2 = plant.runStride(spec);
  ASSERT_TRUE(s2.ok) << s2.status;
  // No reset: the second stride starts exactly where the first ended.
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(s2.start_state[static_cast<std::size_t>(i)],
                s1.final_state[static_cast<std::size_t>(i)], 1e-9);
  EXPECT_NEAR(s2.start_time_s, s1.duration_s, 1e-12);
  EXPECT_GE(s1.duration_s, plan.takeoffTime() - 1e-12);
  EXPECT_LE(s1.duration_s, spec.max_end_s + 1e-12);
  if (s1.duration_s < spec.max_end_s - 1e-9) {
    // Ended at an apex: vertical velocity near zero. The ballistic prediction
    // uses the trunk origin (legs swing in flight), so it may overshoot a little.
    EXPECT_LT(std::abs(s1.final_state[4]), 0.1);
    EXPECT_LT(s1.final_state[4], plant.apex_tolerance_mps + 1e-12);
  }
  ASSERT_FALSE(s1.t_s.empty());
  EXPECT_NEAR(s1.t_s.back(), s1.duration_s, 1e-9);
  EXPECT_GT(s1.distance_m, 0.0);
  // A cycle can continue from a saved plant state: the next stride starts exactly there.
  SimContinuousPlant again(cfg);
  EXPECT_FALSE(again.resetToFullState({1.0, 2.0}));
  ASSERT_TRUE(again.resetToFullState(plant.fullState()));
  const StrideResult s3 = again.runStride(spec);
  // (the push-off stride is unstable in pitch: the third one may fall; only its start matters)
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(s3.start_state[static_cast<std::size_t>(i)],
                s2.final_state[static_cast<std::size_t>(i)], 1e-9);
}

TEST(SimLearning, TouchdownSyncStartsTheStanceAtTheActualTouchdown) {
  // Start 10 cm above the plan's apex: the robot (legs at rest, no flight torques) lands
  // ballistically when the trunk origin is 0.321 m high, ~35 ms after the planned touchdown.
  const sim::SimConfig cfg = simConfig();
  const Plan plan = pushOffPlan();
  FilcConfig fc;
  fc.variance_s2 = 1e-3;
  const FilcProblem problem(plan, fc);
  SagittalState x0 = problem.initialState();
  x0[1] += 0.10;
  const double t_land = std::sqrt(2.0 * (x0[1] - 0.321) / cfg.gravity_mps2);
  ASSERT_GT(t_land, plan.touchdownTime() + 0.02);
  auto firstTorque = [](const StrideResult& r) {
    for (std::size_t i = 0; i < r.t_s.size(); ++i)
      for (double u : r.u_Nm[i])
        if (std::abs(u) > 1.0) return r.t_s[i];
    return -1.0;
  };
  StrideSpec spec;
  spec.profile = problem.profile(Eigen::VectorXd::Zero(problem.numColumns()));
  spec.output_times_s = problem.outputTimes();
  spec.min_end_s = plan.takeoffTime();
  spec.max_end_s = 1.5 * plan.strideTime();
  spec.record_trajectory = true;
  spec.planned_touchdown_s = plan.touchdownTime();
  SimContinuousPlant timed(cfg);
  timed.resetTo(x0);
  const StrideResult a = timed.runStride(spec);
  ASSERT_TRUE(a.ok) << a.status;
  // Time-based: the stance torques start at the planned touchdown, in the air.
  EXPECT_NEAR(firstTorque(a), plan.touchdownTime(), 2.5e-3);
  spec.sync_touchdown = true;
  SimContinuousPlant synced(cfg);
  synced.resetTo(x0);
  const StrideResult b = synced.runStride(spec);
  ASSERT_TRUE(b.ok) << b.status;
  // Synchronised: they start at the touchdown (rounded up to the plan grid).
  EXPECT_GE(firstTorque(b), t_land - 2.5e-3);
  EXPECT_LE(firstTorque(b), t_land + plan.h + 2.5e-3);
  // The stride still ends at an apex after the (delayed) take-off.
  EXPECT_GT(b.duration_s, plan.takeoffTime() + (t_land - plan.touchdownTime()) - plan.h);
  EXPECT_LT(b.final_state[4], synced.apex_tolerance_mps + 1e-12);
}

}  // namespace
}  // namespace pronk::learner
