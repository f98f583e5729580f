// Input cost (issue 13 extension, pronk/learner/input_cost.hpp): R = r G on the learned
// feedforward.
#include <gtest/gtest.h>

#include "linear_plant.hpp"
#include "pronk/common/config.hpp"
#include "pronk/learner/config.hpp"
#include "pronk/learner/input_cost.hpp"
#include "pronk/learner/learning.hpp"
#include "random_matrix.hpp"

namespace pronk::learner {
namespace {

using test::randomMatrix;

FilcConfig linearConfig(double input_weight) {
  FilcConfig cfg;
  cfg.instance_nodes = {70, 85, 100};
  cfg.q = 1.0;
  cfg.s = 1e-9;
  cfg.excitation_amplitude = 0.1;
  cfg.weight_bound = 1e6;
  cfg.add_nominal = false;  // alpha = 0 is zero torque: G measures the whole feedforward
  cfg.input_weight = input_weight;
  return cfg;
}

// integral of sum_inputs u(t)^2 over (and a little beyond) the stance window, midpoint rule.
double feedforwardSquareIntegral(const FeedforwardProfile& p) {
  const int n = 400000;
  const double t0 = p.t_touchdown_s - 0.01, t1 = p.t_takeoff_s + 0.01;
  const double dt = (t1 - t0) / n;
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const auto u = p.evaluate(t0 + (k + 0.5) * dt);
    for (double v : u) sum += v * v * dt;
  }
  return sum;
}

TEST(InputCost, GramIsTheSquareIntegralOfTheFeedforward) {
  // alpha^T G alpha = integral |u_ff|^2 dt of the profile as the plant evaluates it (stance
  // window truncation included), for random weights.
  FilcProblem p(test::linearTestPlan(), linearConfig(0.0));
  const Eigen::MatrixXd G = basisGram(p);
  ASSERT_EQ(G.rows(), p.numColumns());
  EXPECT_LT((G - G.transpose()).cwiseAbs().maxCoeff(), 1e-12 * G.cwiseAbs().maxCoeff());
  for (unsigned seed : {1u, 2u, 3u}) {
    const Eigen::VectorXd a = randomMatrix(p.numColumns(), 1, seed).col(0);
    const double quad = feedforwardSquareIntegral(p.profile(a));
    EXPECT_NEAR(a.dot(G * a), quad, 1e-4 * quad) << "seed " << seed;
  }
  // Columns of different inputs never overlap.
  EXPECT_EQ(G(0, 1), 0.0);
  EXPECT_GT(G(0, 4), 0.0);
}

TEST(InputCost, ZeroWeightGivesTheThesisGainExactly) {
  const Eigen::MatrixXd H = randomMatrix(18, 18, 7);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(18, 10.0);
  const Eigen::VectorXd s = Eigen::VectorXd::Constant(18, 1.0);
  const LqGains g = learningGains(H, q, s, Eigen::MatrixXd::Zero(18, 18));
  const Eigen::MatrixXd L = learningGain(H, q, s);
  EXPECT_TRUE((g.L.array() == L.array()).all());  // bit for bit
  EXPECT_TRUE(g.K.isZero(0.0));
}

TEST(InputCost, StepMinimisesTrackingPlusInputCost) {
  // da = L E - K alpha = argmin |E - H da|_Q^2 + |da|_S^2 + |alpha + da|_R^2 (stacked QR).
  const Eigen::MatrixXd H = randomMatrix(18, 18, 5);
  Eigen::VectorXd q(18), s(18);
  for (int i = 0; i < 18; ++i) {
    q(i) = 0.5 + 0.1 * i;
    s(i) = 2.0 - 0.05 * i;
  }
  const Eigen::MatrixXd B = randomMatrix(18, 18, 9);
  const Eigen::MatrixXd R = 0.3 * B.transpose() * B;  // symmetric PSD
  const LqGains g = learningGains(H, q, s, R);
  const Eigen::VectorXd E = randomMatrix(18, 1, 11).col(0);
  const Eigen::VectorXd alpha = randomMatrix(18, 1, 13).col(0);
  const Eigen::MatrixXd Rh = Eigen::LLT<Eigen::MatrixXd>(R).matrixU();  // R = Rh^T Rh
  Eigen::MatrixXd A(54, 18);
  A << q.cwiseSqrt().asDiagonal() * H, Eigen::MatrixXd(s.cwiseSqrt().asDiagonal()), Rh;
  Eigen::VectorXd b(54);
  b << q.cwiseSqrt().asDiagonal() * E, Eigen::VectorXd::Zero(18), -Rh * alpha;
  const Eigen::VectorXd d_ls = A.colPivHouseholderQr().solve(b);
  EXPECT_LT((g.L * E - g.K * alpha - d_ls).norm(), 1e-10 * d_ls.norm());
  // Wrong sign of the input term is far off (the test can fail).
  EXPECT_GT((g.L * E + g.K * alpha - d_ls).norm(), 1e-2 * d_ls.norm());
}

TEST(InputCost, LargerWeightGivesSmallerFeedforwardForTheSameH) {
  // Same plant, same identified H: learning with a larger input weight ends with a smaller
  // integral |u_ff|^2 and a larger tracking error; weight 0 reproduces the plain run exactly.
  test::LinearPlant plant;
  FilcProblem p0(test::linearTestPlan(), linearConfig(0.0));
  const LiftedModel m = identifyLiftedModel(p0, plant);
  const Eigen::MatrixXd G = basisGram(p0);
  EpisodicOptions opt;
  opt.iterations = 60;
  opt.record_final_trajectory = false;
  double prev_norm = 0.0, prev_mae = 0.0;
  for (double r : {0.0, 1e-4, 1e-3, 1e-2}) {
    FilcProblem p(test::linearTestPlan(), linearConfig(r));
    const EpisodicOutcome out = runEpisodic(p, m, plant, opt);
    ASSERT_EQ(out.status, LearnStatus::kCompleted) << "r " << r << ": " << toString(out.status);
    EXPECT_LT(out.convergence.spectral_radius, 1.0) << "r " << r;
    const double norm = out.final_weights.dot(G * out.final_weights);
    const double mae = out.history.back().mae;
    if (r == 0.0) {
      EXPECT_LT(mae, 1e-6);  // tracks (no input cost)
    } else {
      EXPECT_LT(norm, 0.95 * prev_norm) << "r " << r;
      EXPECT_GT(mae, prev_mae) << "r " << r;
    }
    prev_norm = norm;
    prev_mae = mae;
  }
  // r = 0 through the input-cost path is the thesis update bit for bit.
  FilcUpdater plain(learningGain(p0, m), p0.reference(), p0.wDiagonal(), 1e6, 8);
  const EpisodicOutcome out0 = runEpisodic(p0, m, plant, opt);
  for (int j = 0; j < opt.iterations; ++j) {
    const Eigen::VectorXd a = plain.weights();
    PlantResult r;
    EpisodeSpec spec;
    spec.x0 = p0.initialState();
    spec.profile = p0.profile(a);
    spec.output_times_s = p0.outputTimes();
    spec.duration_s = p0.duration();
    r = plant.run(spec);
    ASSERT_EQ(r.outputs.size(), p0.outputTimes().size());
    EXPECT_EQ(out0.history[static_cast<std::size_t>(j)].mae,
              meanAbsoluteError(p0.reference() - p0.stack(r.outputs)))
        << "iteration " << j;
    plain.observe(p0.stack(r.outputs));
  }
}

// A plant that must never be asked for a stride.
class UnusedContinuousPlant final : public ContinuousPlant {
 public:
  void resetStanding() override { throw std::logic_error("unused"); }
  void resetTo(const SagittalState&) override { throw std::logic_error("unused"); }
  StrideResult runStride(const StrideSpec&) override { throw std::logic_error("unused"); }
};

TEST(InputCost, ContinuousRejectsAnInputWeight) {
  // The input cost is derived for the episodic step only; continuous mode refuses it.
  FilcProblem p(test::linearTestPlan(), linearConfig(1e-3));
  LiftedModel m;
  UnusedContinuousPlant plant;
  ContinuousOptions opt;
  opt.iterations = 1;
  EXPECT_THROW(runContinuous(p, m, plant, opt), std::invalid_argument);
}

TEST(InputCost, ConfigKeyIsOptionalAndChecked) {
  const std::string base =
      "filc:\n  instance_nodes: [75, 100, 150]\n  variance_s2: 0.0004\n  q: 1\n  s: 1\n"
      "  w_scale: [1, 1, 1, 1, 1, 1]\n  add_nominal: true\n  excitation_amplitude_Nms: 0.05\n"
      "  central_differences: false\n  weight_bound_Nms: 20\n  divergence_iterations: 8\n"
      "  double_stride: false\n";
  EXPECT_EQ(filcConfigFromYaml(base).input_weight, 0.0);  // absent = thesis
  EXPECT_EQ(filcConfigFromYaml(base + "  input_weight: 2.5e-4\n").input_weight, 2.5e-4);
  EXPECT_EQ(filcConfigFromYaml(base).input_cost, FilcConfig::InputCost::kTorque);
  EXPECT_EQ(filcConfigFromYaml(base + "  input_cost: power\n").input_cost,
            FilcConfig::InputCost::kPower);
  try {
    filcConfigFromYaml(base + "  input_cost: work\n");
    FAIL() << "unknown input_cost accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("filc.input_cost"), std::string::npos) << e.what();
  }
  try {
    filcConfigFromYaml(base + "  input_weight: -1\n");
    FAIL() << "negative input_weight accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("filc.input_weight"), std::string::npos) << e.what();
  }
  const FilcConfig eff =
      loadFilcConfig(std::string(PRONK_LEARNER_SOURCE_DIR) + "/config/episodic_efficient.yaml");
  EXPECT_EQ(eff.input_cost, FilcConfig::InputCost::kPower);
  EXPECT_GT(eff.input_weight, 0.0);
  // The shipped default does not set it (its run is the thesis update, unchanged).
  EXPECT_EQ(
      loadFilcConfig(std::string(PRONK_LEARNER_SOURCE_DIR) + "/config/episodic.yaml").input_weight,
      0.0);
}

TEST(InputCost, PowerGramIsTheSquaredPowerAlongThePlannedMotion) {
  // alpha^T G_power alpha = integral sum_j (u_ff,j thetadot_j)^2 dt with the plan's stance joint
  // rates; checked against an independent midpoint rule on the elastic plan.
  const Plan plan = readPlanFile(std::string(PRONK_LEARNER_SOURCE_DIR) +
                                 "/../planner/examples/elastic_plan.json");
  FilcConfig cfg = linearConfig(1e-4);
  cfg.instance_nodes = {75, 100, 150};
  cfg.input_cost = FilcConfig::InputCost::kPower;
  FilcProblem p(plan, cfg);
  // Rates: central difference of the planned stance angles at a stance node.
  const int n = (plan.n_td + plan.n_to) / 2;
  const SagittalInput r = planJointRates(plan, plan.t[static_cast<std::size_t>(n)]);
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double fd =
        ((*plan.joint_angles[static_cast<std::size_t>(n + 1)])[i] -
         (*plan.joint_angles[static_cast<std::size_t>(n - 1)])[i]) /
        (plan.t[static_cast<std::size_t>(n + 1)] - plan.t[static_cast<std::size_t>(n - 1)]);
    EXPECT_NEAR(r[i], fd, 1e-12 * (1.0 + std::abs(fd))) << "input " << i;
  }
  const Eigen::MatrixXd G = basisPowerGram(p);
  const FeedforwardProfile base = p.profile(Eigen::VectorXd::Zero(p.numColumns()));
  for (unsigned seed : {4u, 5u}) {
    const Eigen::VectorXd a = randomMatrix(p.numColumns(), 1, seed).col(0);
    const FeedforwardProfile prof = p.profile(a);
    const int m = 100000;
    const double t0 = base.t_touchdown_s, dt = (base.t_takeoff_s - t0) / m;
    double quad = 0.0;
    for (int k = 0; k < m; ++k) {
      const double t = t0 + (k + 0.5) * dt;
      const auto u = prof.evaluate(t);
      const SagittalInput rt = planJointRates(plan, t);
      for (std::size_t i = 0; i < u.size(); ++i) quad += dt * u[i] * u[i] * rt[i] * rt[i];
    }
    EXPECT_NEAR(a.dot(G * a), quad, 1e-3 * quad) << "seed " << seed;
  }
  // The gains use it when input_cost is power (and differ from the torque cost).
  LiftedModel model;
  model.H = randomMatrix(18, 18, 21);
  model.d = Eigen::VectorXd::Zero(18);
  model.variance_s2 = cfg.variance_s2;
  model.instance_nodes = cfg.instance_nodes;
  model.output_times_s = p.outputTimes();
  model.t_touchdown_s = plan.touchdownTime();
  model.t_takeoff_s = plan.takeoffTime();
  model.add_nominal = cfg.add_nominal;
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(18, cfg.q);
  const Eigen::VectorXd sd = Eigen::VectorXd::Constant(18, cfg.s);
  const LqGains gp = learningGains(p, model);
  EXPECT_LT((gp.K - learningGains(model.H, q, sd, 1e-4 * G).K).norm(), 1e-12);
  cfg.input_cost = FilcConfig::InputCost::kTorque;
  const LqGains gt = learningGains(FilcProblem(plan, cfg), model);
  EXPECT_GT((gp.K - gt.K).norm(), 1e-3 * gt.K.norm());
  // A plan without stance joint angles cannot give rates.
  cfg.input_cost = FilcConfig::InputCost::kPower;
  EXPECT_THROW(basisPowerGram(FilcProblem(test::linearTestPlan(), cfg)), std::invalid_argument);
}

}  // namespace
}  // namespace pronk::learner
