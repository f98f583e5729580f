// The planner's contact model option (pronk/planner/contact.hpp): the foot forces against
// Newton's law on the trunk (catches a wrong sign), the cone rows' derivatives against finite
// differences, off = no rows, and a solved plan inside the cone.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "nlp_fd_check.hpp"
#include "pronk/planner/config.hpp"
#include "pronk/planner/nlp.hpp"
#include "pronk/planner/planner.hpp"

namespace pronk::planner {
namespace {

using test::randomPoint;

PlannerConfig smallConfig(double mu) {
  PlannerConfig c = test::smallGridConfig();
  c.contact.friction_mu = mu;
  return c;
}

// The two feet's ground forces are the only forces on the trunk besides gravity (massless
// legs): sum F_x = m xdd and sum F_z = m (zdd + g) of the stance dynamics, for any state and
// torques. A flipped sign or a transposed Jacobian in stanceFootForces breaks it.
TEST(PlannerContact, FootForcesAreTheTrunksNetForce) {
  const ModelParams mp;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Vec6<double> s;
    s << 0.02 * U(rng), 0.26 + 0.02 * U(rng), 0.1 * U(rng), U(rng), U(rng), U(rng);
    const double virt = 0.05 * U(rng);
    const Vec4<double> u(20 * U(rng), 20 * U(rng), 20 * U(rng), 20 * U(rng));
    Vec4<double> theta;
    stanceKinematics<double>(mp, Vec3<double>(s.head<3>()), virt, theta, nullptr);
    std::array<double, 2> fx, fz;
    stanceFootForces<double>(mp, s(2), theta, u, fx, fz);
    const Vec6<double> f = stanceDynamics<double>(mp, s, u, virt);
    EXPECT_NEAR(fx[0] + fx[1], mp.m_kg * f(3), 1e-9 * (1.0 + std::abs(mp.m_kg * f(3))));
    EXPECT_NEAR(fz[0] + fz[1], mp.m_kg * (f(4) + mp.g_mps2), 1e-9 * (1.0 + std::abs(f(4))));
  }
  // Springs compressed (trunk below the rest height), no motor torque: both feet push up.
  Vec4<double> theta;
  stanceKinematics<double>(mp, Vec3<double>(0.0, 0.25, 0.0), 0.0, theta, nullptr);
  std::array<double, 2> fx, fz;
  stanceFootForces<double>(mp, 0.0, theta, Vec4<double>::Zero(), fx, fz);
  EXPECT_GT(fz[0], 0.0);
  EXPECT_GT(fz[1], 0.0);
}

TEST(PlannerContact, ConeRowsAndDerivatives) {
  const double mu = 0.8;
  const PronkNlp nlp(smallConfig(mu)), off(smallConfig(0.0));
  const int n_rows = 4 * 2 * (4 - 0);  // 4 stance intervals x 2 ends x 4 rows
  ASSERT_EQ(nlp.numConstraints(), off.numConstraints() + n_rows);
  std::vector<double> v = randomPoint(nlp, 2);
  const int n = nlp.numVariables(), m = nlp.numConstraints();
  // Row values: mu Fz -+ Fx of the hind and front foot at x_n with u_n (first block).
  std::vector<double> g(m);
  nlp.constraints(v.data(), g.data());
  const PlannerConfig c = smallConfig(mu);
  {
    const int n0 = c.n_td;
    const Vec3<double> q(v[nlp.ix(n0, 0)], v[nlp.ix(n0, 1)], v[nlp.ix(n0, 2)]);
    Vec4<double> theta, u;
    stanceKinematics<double>(c.model, q, v[nlp.ip()], theta, nullptr);
    for (int j = 0; j < 4; ++j) u(j) = v[nlp.iu(n0, j)];
    std::array<double, 2> fx, fz;
    stanceFootForces<double>(c.model, q(2), theta, u, fx, fz);
    const int r = off.numConstraints();
    EXPECT_NEAR(g[r + 0], mu * fz[0] - fx[0], 1e-9);
    EXPECT_NEAR(g[r + 1], mu * fz[0] + fx[0], 1e-9);
    EXPECT_NEAR(g[r + 2], mu * fz[1] - fx[1], 1e-9);
    EXPECT_NEAR(g[r + 3], mu * fz[1] + fx[1], 1e-9);
    std::vector<double> xl, xu, gl, gu;
    nlp.bounds(xl, xu, gl, gu);
    EXPECT_EQ(gl[r], 0.0);
    EXPECT_GT(gu[r], 1e18);  // one-sided
  }
  // Jacobian against central differences of constraints().
  std::vector<double> vals(nlp.jacobianRows().size());
  nlp.jacobian(v.data(), vals.data());
  std::vector<double> dense(static_cast<std::size_t>(n) * m, 0.0);
  for (std::size_t k = 0; k < vals.size(); ++k)
    dense[static_cast<std::size_t>(nlp.jacobianRows()[k]) * n + nlp.jacobianCols()[k]] += vals[k];
  std::vector<double> gp(m), gm(m);
  double worst = 0.0;
  for (int j = 0; j < n; ++j) {
    const double save = v[j];
    v[j] = save + 1e-6;
    nlp.constraints(v.data(), gp.data());
    v[j] = save - 1e-6;
    nlp.constraints(v.data(), gm.data());
    v[j] = save;
    for (int i = 0; i < m; ++i) {
      const double fd = (gp[i] - gm[i]) / 2e-6;
      worst = std::max(
          worst, std::abs(fd - dense[static_cast<std::size_t>(i) * n + j]) / (1.0 + std::abs(fd)));
    }
  }
  EXPECT_LT(worst, 1e-6);
  // Hessian of lambda^T g (cone rows only) against differences of the exact Jacobian.
  std::vector<double> lambda(m, 0.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int i = off.numConstraints(); i < m; ++i) lambda[i] = U(rng);
  const test::SparseHessian H = test::exactHessian(nlp, v.data(), 0.0, lambda.data());
  auto lagGrad = [&](const std::vector<double>& x) {
    std::vector<double> gr(n, 0.0), jv(nlp.jacobianRows().size());
    nlp.jacobian(x.data(), jv.data());
    for (std::size_t k = 0; k < jv.size(); ++k)
      gr[nlp.jacobianCols()[k]] += lambda[nlp.jacobianRows()[k]] * jv[k];
    return gr;
  };
  const test::FdComparison fd = test::compareWithCentralDifferences(H, v, 1e-6, 1e-3, lagGrad);
  EXPECT_LT(fd.worst_relative, 1e-5);
  EXPECT_GT(fd.nonzero, 100);
}

// The thesis elastic case with the cone solves, and its plan (recomputed from the plan file)
// never pulls on the ground and stays inside the cone; the thesis plan does both.
TEST(PlannerContact, SolvedPlanStaysInsideTheCone) {
  PlannerConfig c = loadPlannerConfig(std::string(PRONK_PLANNER_CONFIG_DIR) + "/elastic.yaml");
  auto worstCone = [&](const Plan& p, double mu, double* min_fz) {
    const double virt = 0.5 * (p.foot_x_hind_m + p.foot_x_front_m);
    double worst = 1e9;
    *min_fz = 1e9;
    for (int n = p.n_td; n < p.n_to; ++n) {
      for (int end = 0; end < 2; ++end) {
        const int k = n + end;
        Vec4<double> theta, u;
        stanceKinematics<double>(c.model, Vec3<double>(p.x[k][0], p.x[k][1], p.x[k][2]), virt,
                                 theta, nullptr);
        for (int j = 0; j < 4; ++j) u(j) = p.u[n][j];
        std::array<double, 2> fx, fz;
        stanceFootForces<double>(c.model, p.x[k][2], theta, u, fx, fz);
        for (int leg = 0; leg < 2; ++leg) {
          worst = std::min(worst, mu * fz[leg] - std::abs(fx[leg]));
          *min_fz = std::min(*min_fz, fz[leg]);
        }
      }
    }
    return worst;
  };
  double min_fz = 0.0;
  const SolveResult thesis = solvePlan(c);
  ASSERT_TRUE(thesis.success);
  EXPECT_LT(worstCone(thesis.plan, 0.8, &min_fz), -10.0);  // N: outside the cone
  EXPECT_LT(min_fz, -10.0);                                // pulls on the ground
  c.contact.friction_mu = 0.8;
  const SolveResult r = solvePlan(c);
  ASSERT_TRUE(r.success) << r.plan.solver.status;
  EXPECT_LE(r.plan.solver.constraint_violation, c.solver.feasibility_tol);
  EXPECT_GE(worstCone(r.plan, 0.8, &min_fz), -1e-5);
  EXPECT_GE(min_fz, -1e-5);
  EXPECT_GT(r.plan.cot, thesis.plan.cot);  // a constraint more: not cheaper
  std::printf("thesis CoT %.4f, with the friction cone (mu 0.8) %.4f\n", thesis.plan.cot,
              r.plan.cot);
}

}  // namespace
}  // namespace pronk::planner
