// Energy audit (issue 13, docs/energy.md) on the learner's strides: the balance closes on a
// learned elastic stride, the plan's own audit reproduces the planner's energy, and the
// planner's and the sim's energy definitions agree on the same motion.
#include <gtest/gtest.h>

#include <cmath>

#include "../bench/energy_cases.hpp"
#include "pronk/learner/learning.hpp"

namespace pronk::learner::energy {
namespace {

const std::string kRoot = PRONK_SOURCE_DIR;

struct Case {
  Plan plan;
  learner::FilcConfig cfg;
  sim::SimConfig plant;
};
Case elastic() {
  Case c{readPlanFile(kRoot + "/planner/examples/elastic_plan.json"),
         learner::loadFilcConfig(kRoot + "/learner/config/episodic.yaml"),
         {}};
  c.plant = learnerPlant(kRoot, c.cfg);
  return c;
}

TEST(EnergyAudit, LearnedElasticStrideBalanceCloses) {
  // Weights learned by `pronk-learn --plan planner/examples/elastic_plan.json` (default
  // episodic.yaml, 150 iterations; learner/test/data/elastic_learned_weights.json).
  const Case c = elastic();
  const learner::FilcProblem problem(c.plan, c.cfg);
  const learner::WeightsFile w =
      learner::loadWeights(kRoot + "/learner/test/data/elastic_learned_weights.json");
  ASSERT_EQ(static_cast<std::size_t>(w.alpha.size()), problem.numColumns());
  const Stride s = runStride(c.plant, problem, problem.profile(w.alpha), 0.0);
  ASSERT_EQ(s.result.status, sim::Status::kOk) << s.result.reason;
  // Measured 8.75e-3 when the weights were learned; looser here so that an integrator change
  // (docs/sim.md) does not turn this balance test into a tracking test.
  EXPECT_LT(s.mae, 2e-2) << "the learned stride tracks the plan";
  const sim::EnergyAudit& a = s.result.energy_audit;
  ASSERT_TRUE(a.available);
  EXPECT_LT(std::abs(a.residual()), 0.02 * a.motorAbs())
      << "residual " << a.residual() << " J of motor " << a.motorAbs() << " J";
  for (double term : {a.damping_J, a.contact_damping_J, a.motorNet(), -a.motorNet() + a.motorAbs()})
    EXPECT_GT(std::abs(a.residual() + 2.0 * term), 0.02 * a.motorAbs())
        << "a flipped term " << term << " J must break the balance";
  // Through the learner's plant adapter the same audit reaches PlantResult (summary.json).
  learner::SimEpisodicPlant plant(c.plant);
  learner::EpisodeSpec spec;
  spec.x0 = problem.initialState();
  spec.profile = problem.profile(w.alpha);
  spec.output_times_s = problem.outputTimes();
  spec.duration_s = problem.duration();
  const learner::PlantResult pr = plant.run(spec);
  ASSERT_FALSE(pr.energy_audit.empty());
  double motor_abs = std::nan("");
  for (const auto& [name, value] : pr.energy_audit)
    if (name == "motor_abs_J") motor_abs = value;
  EXPECT_NEAR(motor_abs, pr.energy_J, 1e-9 * pr.energy_J);
}

TEST(EnergyAudit, StiffStrideBalanceClosesWithTheContactReleaseLoss) {
  // The stiff stride's balance missed 1.7 J open loop (13 % of the motor energy, at every step
  // size and both schemes) until the clipped Hunt-Crossley release was booked: a foot leaving
  // faster than 1 / c keeps penetrating with fn = 0, its contact-spring energy decays with no
  // force doing work (a loss). With it the balance converges to 0 with the step
  // (docs/energy.md); what remains on stiff.yaml (ROS2, 0.5 ms) is the scheme's error (+1.3 J
  // open loop, 10 %), so this test runs the stiff plant on ROS34PW2 (measured 0.7 % / 0.6 %)
  // and on ROS2 at a 0.1 ms stance step (measured 0.04 % / 0.2 %).
  Case c{readPlanFile(kRoot + "/planner/examples/stiff_plan.json"),
         learner::loadFilcConfig(kRoot + "/learner/config/episodic_stiff.yaml"),
         {}};
  c.plant = learnerPlant(kRoot, c.cfg);
  const learner::FilcProblem problem(c.plan, c.cfg);
  // pronk-learn --plan planner/examples/stiff_plan.json (episodic_stiff.yaml, 150 it., MAE 1.96e-3)
  const learner::WeightsFile w =
      learner::loadWeights(kRoot + "/learner/test/data/stiff_learned_weights.json");
  ASSERT_EQ(static_cast<std::size_t>(w.alpha.size()), problem.numColumns());
  sim::SimConfig ros34 = c.plant;
  ros34.integrator.scheme = sim::IntegratorConfig::Scheme::kRos34pw2;
  sim::SimConfig ros2_fine = c.plant;
  ros2_fine.integrator.scheme = sim::IntegratorConfig::Scheme::kRos2;
  ros2_fine.integrator.stance_step_s = 1e-4;
  for (const auto& [name, plant] :
       {std::pair{"ros34pw2", ros34}, std::pair{"ros2 0.1 ms", ros2_fine}}) {
    for (bool learned : {false, true}) {
      const FeedforwardProfile prof =
          learned ? problem.profile(w.alpha) : problem.openLoopProfile();
      const Stride s = runStride(plant, problem, prof, 0.0);
      const std::string what = std::string(name) + (learned ? " learned" : " open loop");
      ASSERT_EQ(s.result.status, sim::Status::kOk) << what << ": " << s.result.reason;
      const sim::EnergyAudit& a = s.result.energy_audit;
      ASSERT_TRUE(a.available);
      EXPECT_LT(std::abs(a.residual()), 0.02 * a.motorAbs())
          << what << ": residual " << a.residual() << " J of motor " << a.motorAbs() << " J";
      // Contact losses are large here; flipping them (or the motor work) must break it.
      for (double term : {a.contact_damping_J, a.contact_friction_J, a.motorNet()})
        EXPECT_GT(std::abs(a.residual() + 2.0 * term), 0.02 * a.motorAbs())
            << what << ": a flipped term " << term << " J must break the balance";
    }
  }
}

TEST(EnergyAudit, PlanAuditReproducesThePlannersEnergy) {
  for (const char* name : {"elastic", "stiff"}) {
    const Plan plan = readPlanFile(kRoot + "/planner/examples/" + name + "_plan.json");
    const planner::PlanEnergyAudit a = planner::auditPlan(plan);
    EXPECT_NEAR(a.energy_planner_J, plan.energy_J, 1e-9 * plan.energy_J) << name;
    EXPECT_NEAR(a.cot, plan.cot, 1e-6 * plan.cot) << name;
    // Massless legs, no losses: trunk + spring energy change = motor work over stance
    // (RK4 on the plan grid); a wrong sign on the motor or spring work would not close.
    const double scale = a.motor_exact_abs_J;
    EXPECT_LT(std::abs(a.residual_J), 0.02 * scale) << name << " residual " << a.residual_J;
    double pos = 0.0;
    for (double v : a.motor_exact_pos_J) pos += v;
    EXPECT_GT(std::abs(a.residual_J - 2.0 * pos), 0.02 * scale) << name << ": flipped sign";
    // The NLP's left rectangle underestimates the integral along the model's own motion
    // (measured: elastic 4.64 vs 6.0 J, docs/energy.md); the fine integral bounds the exact
    // ZOH interval work from above.
    EXPECT_GE(a.motor_fine_abs_J, a.motor_exact_abs_J - 1e-9) << name;
    EXPECT_GT(a.motor_fine_abs_J, a.energy_planner_J) << name;
    if (std::string(name) == "stiff") {
      EXPECT_EQ(a.spring_stored_J, 0.0);
    } else {
      EXPECT_GT(a.spring_stored_J, 0.0);
    }
  }
}

TEST(EnergyAudit, PlannerAndSimDefinitionsAgreeOnTheSameMotion) {
  // The plan torques open loop on the learner's plant: the planner's formula on the sim's
  // joint rates (sub-sampled 16x on the plan grid) equals the sim's integral of |tau qd| over
  // the planned stance window up to the quadrature - the definitions are the same quantity; the
  // plan differs from the robot through the motion (joint rates), not through the accounting.
  const Case c = elastic();
  const learner::FilcProblem problem(c.plan, c.cfg);
  const FeedforwardProfile ol = problem.openLoopProfile();
  constexpr int kSub = 16;
  const Stride s = runStride(c.plant, problem, ol, kSub / c.plan.h);
  ASSERT_EQ(s.result.status, sim::Status::kOk) << s.result.reason;
  const double e_grid = plannerDefinitionOnSim(c.plan, ol, s.result);
  const double e_def = plannerDefinitionOnSim(c.plan, ol, s.result, kSub);
  const sim::EnergyAudit& a = s.result.energy_audit;
  double hips = 0.0;  // PD on the hips: not a planner joint
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int j = jointIndex(leg, kHip);
    hips += a.motor_pos_stance_J[j] - a.motor_neg_stance_J[j] + a.motor_pos_flight_J[j] -
            a.motor_neg_flight_J[j];
  }
  const double e_sim = a.motor_abs_planned_stance_J;
  EXPECT_NEAR(e_def, e_sim, 0.03 * e_sim + hips) << "planner def " << e_def << " sim " << e_sim;
  // On the plan's own grid the left rectangle misses part of it (the same quadrature gap as
  // on the plan itself).
  EXPECT_LT(e_grid, e_def);
  // ... and both are far from the plan's own value: the motion differs.
  EXPECT_GT(e_sim, 2.0 * c.plan.energy_J);
}

// Issue 13 goals 2 and 3 (docs/energy.md "A planner model option"): on the plan of the loss
// model (planner/config/elastic_audit.yaml) the shipped learner config learns a gait that
// tracks to MAE <= 1e-2 at a CoT <= 1.5x the planned one and <= the thesis' learned 0.765.
// Measured when shipped: MAE 7.56e-3, CoT 0.520 = 1.39x of 0.375 (neighbouring settings:
// 1.33-1.39x, MAE 7.2e-3 - 9.0e-3); on the thesis plan the same keys miss (1.51e-2 / 0.709).
TEST(EnergyAudit, LossModelPlanIsLearnedWithinOneAndAHalfTimesItsPlannedCot) {
  const Plan plan = readPlanFile(kRoot + "/planner/examples/elastic_audit_plan.json");
  const learner::FilcConfig cfg =
      learner::loadFilcConfig(kRoot + "/learner/config/episodic_audit.yaml");
  const learner::FilcProblem problem(plan, cfg);
  auto plant = learner::makeSimEpisodicPlant(learnerPlant(kRoot, cfg), 2);
  const learner::LiftedModel model = learner::identifyLiftedModel(problem, *plant);
  learner::EpisodicOptions opt;
  opt.iterations = 150;
  opt.record_final_trajectory = false;
  const learner::EpisodicOutcome out = learner::runEpisodic(problem, model, *plant, opt);
  ASSERT_TRUE(out.final_run.ok) << out.final_run.status;
  const double mae =
      learner::meanAbsoluteError(problem.reference() - problem.stack(out.final_run.outputs));
  const double cot = out.final_run.cot;
  std::printf("loss-model plan: planned CoT %.4f, learned MAE %.3e CoT %.4f (%.2fx)\n", plan.cot,
              mae, cot, cot / plan.cot);
  EXPECT_LE(mae, 1e-2);
  EXPECT_LE(cot, 1.5 * plan.cot);
  EXPECT_LE(cot, 0.765);
}

}  // namespace
}  // namespace pronk::learner::energy
