// Extensions of the thesis method (docs/learner.md "Extensions"): Broyden secant
// update of H and the backtracking step control.
#include <gtest/gtest.h>

#include <cmath>

#include "linear_plant.hpp"
#include "pronk/learner/config.hpp"
#include "pronk/learner/learning.hpp"
#include "random_matrix.hpp"

namespace pronk::learner {
namespace {

FilcConfig squareConfig() {
  FilcConfig cfg;
  cfg.instance_nodes = {70, 85, 100};  // inside stance: H (18 x 18) has full rank
  cfg.q = 1.0;
  cfg.s = 1e-9;
  cfg.excitation_amplitude = 0.1;
  cfg.weight_bound = 1e6;
  return cfg;
}

using test::randomMatrix;

TEST(Broyden, SatisfiesTheSecantConditionAndKeepsTheComplement) {
  const Eigen::MatrixXd H = randomMatrix(6, 4, 1);
  const Eigen::VectorXd da = randomMatrix(4, 1, 2).col(0);
  const Eigen::VectorXd dY = randomMatrix(6, 1, 3).col(0);
  const Eigen::MatrixXd Hn = broydenUpdate(H, da, dY);
  EXPECT_LT((Hn * da - dY).norm(), 1e-12);
  // A direction orthogonal to da is mapped as before.
  Eigen::VectorXd v = randomMatrix(4, 1, 4).col(0);
  v -= v.dot(da) / da.squaredNorm() * da;
  EXPECT_LT((Hn * v - H * v).norm(), 1e-12);
  // A zero step leaves H unchanged; wrong sizes name the argument.
  EXPECT_EQ(broydenUpdate(H, Eigen::VectorXd::Zero(4), dY), H);
  EXPECT_THROW(broydenUpdate(H, Eigen::VectorXd::Zero(3), dY), std::invalid_argument);
}

TEST(Broyden, OrthogonalStepsOnALinearPlantReproduceItsH) {
  // Y = d + H_true alpha; start from a wrong model, take n orthogonal steps.
  const int n = 18;
  const Eigen::MatrixXd H_true = randomMatrix(n, n, 7);
  const Eigen::VectorXd d = randomMatrix(n, 1, 8).col(0);
  Eigen::MatrixXd H = H_true + 0.5 * randomMatrix(n, n, 9);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(randomMatrix(n, n, 10));
  const Eigen::MatrixXd Qm = qr.householderQ();
  Eigen::VectorXd alpha = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd Y = d;
  for (int k = 0; k < n; ++k) {
    EXPECT_GT((H - H_true).norm(), 1e-9) << "not exact before step " << k;
    const Eigen::VectorXd a_next = alpha + 0.3 * Qm.col(k);
    const Eigen::VectorXd Y_next = d + H_true * a_next;
    H = broydenUpdate(H, a_next - alpha, Y_next - Y);
    alpha = a_next;
    Y = Y_next;
  }
  EXPECT_LT((H - H_true).norm(), 1e-10 * H_true.norm());
}

TEST(Broyden, LearningWithAWrongModelStillConverges) {
  // H scaled by 2.5: the fixed-gain step undershoots; with Broyden the model is
  // corrected along the learning directions and the error falls much further.
  test::LinearPlant plant;
  FilcConfig cfg = squareConfig();
  cfg.s = 1e-6;
  FilcProblem p(test::linearTestPlan(), cfg);
  LiftedModel m = identifyLiftedModel(p, plant);
  m.H *= 2.5;
  EpisodicOptions opt;
  opt.iterations = 12;
  opt.record_final_trajectory = false;
  const EpisodicOutcome fixed = runEpisodic(p, m, plant, opt);
  cfg.model_update = FilcConfig::ModelUpdate::kBroyden;
  FilcProblem pb(test::linearTestPlan(), cfg);
  const EpisodicOutcome broyden = runEpisodic(pb, m, plant, opt);
  ASSERT_EQ(fixed.status, LearnStatus::kCompleted);
  ASSERT_EQ(broyden.status, LearnStatus::kCompleted);
  EXPECT_LT(broyden.history.back().mae, 1e-2 * fixed.history.back().mae)
      << "fixed " << fixed.history.back().mae << " broyden " << broyden.history.back().mae;
}

TEST(StepControl, NeverContinuesFromAWorseTrial) {
  // The model under-estimates the plant 3x: the full step over-shoots
  // (I - L H = -2: the thesis rule diverges) and backtracking must save it.
  test::LinearPlant plant;
  FilcConfig cfg = squareConfig();
  cfg.divergence_iterations = 6;
  FilcProblem p(test::linearTestPlan(), cfg);
  LiftedModel m = identifyLiftedModel(p, plant);
  m.H /= 3.0;
  EpisodicOptions opt;
  opt.iterations = 30;
  opt.record_final_trajectory = false;
  const EpisodicOutcome plain = runEpisodic(p, m, plant, opt);
  EXPECT_EQ(plain.status, LearnStatus::kDiverged);

  cfg.step_control = FilcConfig::StepControl::kBacktrack;
  cfg.step_shrink = 0.5;
  FilcProblem pc(test::linearTestPlan(), cfg);
  // Drive the updater by hand to see every trial.
  const Eigen::MatrixXd L =
      learningGain(m.H, Eigen::VectorXd::Ones(18), Eigen::VectorXd::Constant(18, cfg.s));
  FilcUpdater upd(L, pc.reference(), pc.wDiagonal(), cfg.weight_bound, cfg.divergence_iterations);
  upd.enableStepControl(cfg.step_shrink);
  double best = std::numeric_limits<double>::infinity();
  int rejected = 0;
  for (int j = 0; j < 40 && upd.status() == LearnStatus::kRunning; ++j) {
    EpisodeSpec s;
    s.x0 = pc.initialState();
    s.profile = pc.profile(upd.weights());
    s.output_times_s = pc.outputTimes();
    s.duration_s = pc.duration();
    const Eigen::VectorXd alpha_trial = upd.weights();
    const FilcUpdater::Step st = upd.observe(pc.stack(plant.run(s).outputs));
    EXPECT_EQ(upd.lastTrialWeights(), alpha_trial);
    if (st.metric < best) {
      EXPECT_TRUE(upd.lastAccepted());
      best = st.metric;
    } else {
      EXPECT_FALSE(upd.lastAccepted());
      ++rejected;
    }
    // The best error never increases and the kept weights are those of the best trial.
    EXPECT_DOUBLE_EQ(upd.bestError(), best);
  }
  EXPECT_GT(rejected, 0);
  EXPECT_EQ(upd.status(), LearnStatus::kRunning);
  EXPECT_LT(upd.bestMae(), 1e-5 * plain.history.front().mae);

  const EpisodicOutcome ctl = runEpisodic(pc, m, plant, opt);
  EXPECT_EQ(ctl.status, LearnStatus::kCompleted) << toString(ctl.status);
  EXPECT_LT(ctl.best_mae, 1e-4 * ctl.history.front().mae);
}

TEST(StepControl, RejectionsStopAsDivergence) {
  // A wrong-sign model: every trial is worse, the scale shrinks, and the run stops
  // after divergence_iterations rejections with the initial (best) weights.
  test::LinearPlant plant;
  FilcConfig cfg = squareConfig();
  cfg.divergence_iterations = 4;
  cfg.step_control = FilcConfig::StepControl::kBacktrack;
  FilcProblem p(test::linearTestPlan(), cfg);
  LiftedModel m = identifyLiftedModel(p, plant);
  m.H = -m.H;
  EpisodicOptions opt;
  opt.iterations = 50;
  opt.record_final_trajectory = false;
  const EpisodicOutcome out = runEpisodic(p, m, plant, opt);
  EXPECT_EQ(out.status, LearnStatus::kDiverged);
  EXPECT_EQ(out.history.size(), 5u);
  EXPECT_EQ(out.best_weights, Eigen::VectorXd::Zero(18));
}

TEST(ExtensionConfig, KeysAreOptionalAndStrict) {
  const std::string base =
      "filc:\n  instance_nodes: [75, 100, 150]\n  variance_s2: 0.0004\n  q: 1\n  s: 1\n"
      "  w_scale: [1, 1, 1, 1, 1, 1]\n  add_nominal: true\n  excitation_amplitude_Nms: 0.05\n"
      "  central_differences: false\n  weight_bound_Nms: 20\n  divergence_iterations: 8\n"
      "  double_stride: false\n";
  const FilcConfig thesis = filcConfigFromYaml(base);
  EXPECT_EQ(thesis.model_update, FilcConfig::ModelUpdate::kFixed);
  EXPECT_EQ(thesis.step_control, FilcConfig::StepControl::kNone);
  EXPECT_EQ(thesis.output_point, "trunk_origin");
  const FilcConfig ext = filcConfigFromYaml(base +
                                            "  model_update: broyden\n  step_control: backtrack\n"
                                            "  step_shrink: 0.25\n  output_point: com\n"
                                            "  reidentify_every: 5\n");
  EXPECT_EQ(ext.model_update, FilcConfig::ModelUpdate::kBroyden);
  EXPECT_EQ(ext.step_control, FilcConfig::StepControl::kBacktrack);
  EXPECT_DOUBLE_EQ(ext.step_shrink, 0.25);
  EXPECT_EQ(ext.output_point, "com");
  EXPECT_EQ(ext.reidentify_every, 5);
  for (const char* bad :
       {"  model_update: newton\n", "  step_shrink: 1.5\n", "  output_point: hips\n"}) {
    try {
      filcConfigFromYaml(base + bad);
      FAIL() << "accepted " << bad;
    } catch (const std::exception& e) {
      const std::string key = std::string(bad).substr(2, std::string(bad).find(':') - 2);
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

// Flight posture (FilcConfig::flight_posture): the PD reference holds a leg at the posture against
// its parallel spring (thigh Kp 60, spring 16 N m/rad: q_ref beyond q, away from the rest), hips
// keep the hold reference; the problem gives the plan's touchdown joint angles.
TEST(FlightPosture, PdReferenceHoldsTheLegAgainstItsSpring) {
  std::array<double, kNumJoints> kp{}, k{}, rest{}, hold{};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int j = 0; j < kJointsPerLeg; ++j) kp[jointIndex(leg, j)] = 60.0;
    k[jointIndex(leg, kThigh)] = 16.0;
    k[jointIndex(leg, kCalf)] = 6.0;
    rest[jointIndex(leg, kThigh)] = kRestThighRad;
    rest[jointIndex(leg, kCalf)] = kRestCalfRad;
    hold[jointIndex(leg, kHip)] = 0.01;
  }
  hold[jointIndex(kFR, kThigh)] = kRestThighRad;
  const SagittalInput q{0.60, -1.60, 0.55, -1.50};  // hind thigh, hind calf, front thigh, calf
  const auto ref = flightPdReference(q, kp, k, rest, hold);
  for (int j = 0; j < kNumJoints; ++j) {
    const int s = sagittalInputForJoint(j);
    if (s < 0) {
      EXPECT_EQ(ref[j], hold[j]) << "hip " << j;
      continue;
    }
    // Equilibrium: kp (q_ref - q) + k (rest - q) = 0 at the posture.
    EXPECT_NEAR(kp[j] * (ref[j] - q[s]) + k[j] * (rest[j] - q[s]), 0.0, 1e-12) << "joint " << j;
  }
  const int fr_thigh = jointIndex(kFR, kThigh);
  EXPECT_LT(ref[fr_thigh], 0.55);  // beyond the posture, away from the rest 0.785
  EXPECT_NEAR(ref[fr_thigh], 0.55 + 16.0 / 60.0 * (0.55 - kRestThighRad), 1e-12);
  kp.fill(0.0);  // no PD: nothing to hold with, the hold reference stays
  EXPECT_EQ(flightPdReference(q, kp, k, rest, hold), hold);
}

TEST(FlightPosture, ProblemGivesThePlansTouchdownAngles) {
  const Plan plan = readPlanFile(PRONK_LEARNER_SOURCE_DIR "/../planner/examples/elastic_plan.json");
  FilcConfig c = loadFilcConfig(PRONK_LEARNER_SOURCE_DIR "/config/continuous.yaml");
  EXPECT_EQ(c.flight_posture, FilcConfig::FlightPosture::kNone);  // off by default
  EXPECT_FALSE(FilcProblem(plan, c).flightPosture().has_value());
  c = loadFilcConfig(PRONK_LEARNER_SOURCE_DIR "/config/continuous.yaml",
                     {"filc.flight_posture=descent"});
  const FilcProblem p(plan, c);
  ASSERT_TRUE(p.flightPosture().has_value());
  EXPECT_TRUE(p.flightPostureUntilTouchdown());
  const SagittalInput td = *plan.joint_angles.at(static_cast<std::size_t>(plan.n_td));
  for (int i = 0; i < kNumSagittalInputs; ++i) EXPECT_EQ((*p.flightPosture())[i], td[i]);
  EXPECT_LT(td[0], kRestThighRad - 0.1);  // the plan lands with the hind foot forward
  c.flight_posture = FilcConfig::FlightPosture::kFlight;
  EXPECT_FALSE(FilcProblem(plan, c).flightPostureUntilTouchdown());
  Plan bare = plan;
  bare.joint_angles.assign(bare.joint_angles.size(), std::nullopt);
  try {
    FilcProblem bad(bare, c);
    FAIL() << "a plan without joint angles was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("flight_posture"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pronk::learner
