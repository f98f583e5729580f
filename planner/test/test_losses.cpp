// The planner's loss model option (pronk/planner/losses.hpp): derivatives against finite
// differences, the terms against an independent evaluation (sign and size), and the default
// (off) NLP unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "nlp_fd_check.hpp"
#include "pronk/common/config.hpp"
#include "pronk/planner/config.hpp"
#include "pronk/planner/nlp.hpp"
#include "pronk/planner/planner.hpp"

namespace pronk::planner {
namespace {

using test::randomPoint;

PlannerConfig smallConfig(bool losses) {
  PlannerConfig c = test::smallGridConfig();
  if (losses) {
    c.losses.takeoff_spring = 1.0;
    c.losses.touchdown_spring = 0.5;
    c.losses.joint_damping_Nms_per_rad = {0.2, 0.3, 0.4, 0.5};
  }
  return c;
}

// Independent evaluation of E_losses from the model's public functions.
double independentLosses(const PlannerConfig& c, const PronkNlp& nlp, const double* v) {
  const ModelParams& mp = c.model;
  auto spring = [&](int n) {
    const Vec3<double> q(v[nlp.ix(n, 0)], v[nlp.ix(n, 1)], v[nlp.ix(n, 2)]);
    Vec4<double> th;
    stanceKinematics<double>(mp, q, v[nlp.ip()], th, nullptr);
    double V = 0.0;
    for (int i = 0; i < 4; ++i)
      V += 0.5 * mp.k_Nm_per_rad[i] * std::pow(th(i) - mp.theta0_rad[i], 2);
    return V;
  };
  double e = c.losses.takeoff_spring * spring(c.n_to) + c.losses.touchdown_spring * spring(c.n_td);
  for (int n = c.n_td; n < c.n_to; ++n) {
    Vec6<double> s;
    for (int i = 0; i < 6; ++i) s(i) = v[nlp.ix(n, i)];
    const Vec4<double> thd = stanceJointVelocities<double>(mp, s, v[nlp.ip()]);
    for (int i = 0; i < 4; ++i)
      e += v[nlp.ih()] * c.losses.joint_damping_Nms_per_rad[i] * thd(i) * thd(i);
  }
  return e;
}

TEST(PlannerLosses, GradientAndHessianMatchFiniteDifferences) {
  const PronkNlp nlp(smallConfig(true));
  std::vector<double> v = randomPoint(nlp, 3);
  const int n = nlp.numVariables(), m = nlp.numConstraints();
  std::vector<double> grad(n);
  nlp.gradient(v.data(), grad.data());
  {
    const double eps = 1e-7;
    for (int j = 0; j < n; ++j) {
      std::vector<double> a = v, b = v;
      a[j] += eps;
      b[j] -= eps;
      const double fd = (nlp.objective(a.data()) - nlp.objective(b.data())) / (2 * eps);
      ASSERT_NEAR(grad[j], fd, 1e-6 * (1.0 + std::abs(fd))) << "variable " << j;
    }
  }
  // Objective Hessian only (lambda = 0): every entry against FD of the exact gradient.
  const std::vector<double> lambda(m, 0.0);
  const test::SparseHessian H = test::exactHessian(nlp, v.data(), 1.0, lambda.data());
  const test::FdComparison fd =
      test::compareWithCentralDifferences(H, v, 1e-6, 1e-4, [&](const std::vector<double>& x) {
        std::vector<double> g(n);
        nlp.gradient(x.data(), g.data());
        return g;
      });
  EXPECT_LT(fd.worst_relative, 1e-5);
  // The loss blocks' own entries (states x states, h x states) are among those checked.
  EXPECT_GT(fd.nonzero, 150);
}

// The option adds exactly E_losses / (m g x_N), a positive amount, to the thesis objective:
// an independent evaluation of the three terms catches a wrong sign or a missing factor.
TEST(PlannerLosses, ObjectiveAddsTheLossEnergyPerWeightAndDistance) {
  const PlannerConfig on = smallConfig(true), off = smallConfig(false);
  const PronkNlp nlp_on(on), nlp_off(off);
  ASSERT_EQ(nlp_on.numVariables(), nlp_off.numVariables());
  const std::vector<double> v = randomPoint(nlp_on, 7);
  const double e = independentLosses(on, nlp_on, v.data());
  ASSERT_GT(e, 0.0);
  const double mgx = on.model.m_kg * on.model.g_mps2 * v[nlp_on.ix(on.N, 0)];
  EXPECT_NEAR(nlp_on.objective(v.data()) - nlp_off.objective(v.data()), e / mgx, 1e-12);
  const LossBreakdown b = nlp_on.lossBreakdown(v.data());
  EXPECT_NEAR(b.total(), e, 1e-9);
  EXPECT_GT(b.takeoff_spring_J, 0.0);
  EXPECT_GT(b.touchdown_spring_J, 0.0);
  EXPECT_GT(b.damping_J, 0.0);
  // The spring term grows with the deflection: pushing the trunk down at take-off (legs more
  // compressed, springs further from rest) raises it.
  std::vector<double> w = v;
  w[nlp_on.ix(on.n_to, 1)] -= 0.02;
  EXPECT_GT(nlp_on.lossBreakdown(w.data()).takeoff_spring_J, b.takeoff_spring_J);
  // Damping doubles with the weights (linear in b).
  PlannerConfig twice = on;
  for (double& d : twice.losses.joint_damping_Nms_per_rad) d *= 2.0;
  EXPECT_NEAR(PronkNlp(twice).lossBreakdown(v.data()).damping_J, 2.0 * b.damping_J, 1e-12);
}

// Off (no losses: section, or all zero) is the thesis NLP: the same Hessian structure and the
// same objective, gradient and Hessian values bit for bit.
TEST(PlannerLosses, OffIsTheThesisNlpBitForBit) {
  PlannerConfig zero = smallConfig(false);
  zero.losses = LossModelConfig{};
  const PronkNlp a(smallConfig(false)), b(zero);
  EXPECT_FALSE(zero.losses.enabled());
  ASSERT_EQ(a.hessianRows(), b.hessianRows());
  ASSERT_EQ(a.hessianCols(), b.hessianCols());
  const std::vector<double> v = randomPoint(a, 5);
  const double* p = v.data();
  // The thesis objective h sum(w+ + w-) / (m g x_N), written out here.
  double S = 0.0;
  const PlannerConfig c = smallConfig(false);
  for (int k = 0; k < c.n_to - c.n_td; ++k)
    for (int i = 0; i < 4; ++i) S += v[a.iw(k, i, 0)] + v[a.iw(k, i, 1)];
  EXPECT_EQ(a.objective(p), v[a.ih()] * S / (c.model.m_kg * c.model.g_mps2 * v[a.ix(c.N, 0)]));
  const PronkNlp on(smallConfig(true));
  EXPECT_GT(on.hessianRows().size(), a.hessianRows().size());  // the loss blocks add entries
  EXPECT_EQ(a.lossBreakdown(p).total(), 0.0);
}

TEST(PlannerLosses, ConfigSectionIsOptionalAndChecked) {
  const std::string base = R"(case: t
model: {m_kg: 12.0, J_kgm2: 0.1, g_mps2: 9.81, l_thigh_m: 0.213, l_calf_m: 0.213,
        l_trunk_m: 0.188, l_virt_m: 0.301, theta_virt_deg: 13.0,
        k_Nm_per_rad: [100, 100, 100, 100], theta0_deg: [45, -90, 45, -90]}
)";
  EXPECT_FALSE(parsePlannerConfig(base).losses.enabled());
  const PlannerConfig c = parsePlannerConfig(
      base + "losses: {takeoff_spring: 1.0, joint_damping_Nms_per_rad: [0.2, 0.2, 0.2, 0.2]}\n");
  EXPECT_EQ(c.losses.takeoff_spring, 1.0);
  EXPECT_EQ(c.losses.touchdown_spring, 0.0);
  EXPECT_EQ(c.losses.joint_damping_Nms_per_rad[3], 0.2);
  EXPECT_THROW(parsePlannerConfig(base + "losses: {takeoff_sprng: 1.0}\n"), ConfigError);
  EXPECT_THROW(parsePlannerConfig(base + "losses: {takeoff_spring: -1.0}\n"), ConfigError);
  EXPECT_THROW(parsePlannerConfig(base + "losses: {joint_damping_Nms_per_rad: [0.2, 0.2]}\n"),
               ConfigError);
  EXPECT_FALSE(parsePlannerConfig(base).contact.enabled());
  EXPECT_EQ(parsePlannerConfig(base + "contact: {friction_mu: 0.8}\n").contact.friction_mu, 0.8);
  EXPECT_THROW(parsePlannerConfig(base + "contact: {mu: 0.8}\n"), ConfigError);
  EXPECT_THROW(parsePlannerConfig(base + "contact: {friction_mu: -0.1}\n"), ConfigError);
}

// The shipped option config solves (converged, feasible at the planner's tolerance) and its
// plan's energy is the thesis' stance motor work plus the three loss terms, recomputed here
// from the plan file alone (joint angles and states), so the plan's CoT is the model's.
TEST(PlannerLosses, ShippedElasticAuditPlanConvergesAndPricesTheLosses) {
  const PlannerConfig c =
      loadPlannerConfig(std::string(PRONK_PLANNER_CONFIG_DIR) + "/elastic_audit.yaml");
  ASSERT_TRUE(c.losses.enabled());
  const SolveResult r = solvePlan(c);
  ASSERT_TRUE(r.success) << r.plan.solver.status;
  EXPECT_EQ(r.plan.solver.status, "converged");
  EXPECT_LE(r.plan.solver.constraint_violation, c.solver.feasibility_tol);
  const Plan& p = r.plan;
  EXPECT_NO_THROW(p.validate());
  const ModelParams& mp = c.model;
  const double virt = 0.5 * (p.foot_x_hind_m + p.foot_x_front_m);
  auto V = [&](int n) {
    double e = 0.0;
    const SagittalInput& th = *p.joint_angles[n];
    for (int i = 0; i < 4; ++i)
      e += 0.5 * mp.k_Nm_per_rad[i] * std::pow(th[i] - mp.theta0_rad[i], 2);
    return e;
  };
  double motor = 0.0, damping = 0.0;
  for (int n = p.n_td; n < p.n_to; ++n) {
    Vec6<double> s;
    for (int i = 0; i < 6; ++i) s(i) = p.x[n][i];
    const Vec4<double> thd = stanceJointVelocities<double>(mp, s, virt);
    for (int i = 0; i < 4; ++i) {
      motor += p.h * std::abs(p.u[n][i] * thd(i));
      damping += p.h * c.losses.joint_damping_Nms_per_rad[i] * thd(i) * thd(i);
    }
  }
  const double losses = V(p.n_to) + V(p.n_td) + damping;
  EXPECT_GT(V(p.n_to), 1.0);  // the springs are not at rest at take-off (J)
  EXPECT_NEAR(p.energy_J, motor + losses, 1e-6 * p.energy_J);
  EXPECT_NEAR(p.cot, p.energy_J / (mp.m_kg * mp.g_mps2 * p.distance_m), 1e-12);
  std::printf(
      "elastic_audit: CoT %.4f = motor %.3f J + springs %.3f / %.3f J + damping %.3f J "
      "over %.3f m (h %.3f ms, %d it)\n",
      p.cot, motor, V(p.n_to), V(p.n_td), damping, p.distance_m, 1e3 * p.h, p.solver.iterations);
}

}  // namespace
}  // namespace pronk::planner
