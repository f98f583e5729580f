// Full N = 150 solves of both thesis cases (a few seconds each on an idle
// core) and the strict config loader.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "pronk/common/config.hpp"
#include "pronk/planner/config.hpp"
#include "pronk/planner/planner.hpp"

#ifndef PRONK_PLANNER_CONFIG_DIR
#error "PRONK_PLANNER_CONFIG_DIR must be defined"
#endif

namespace pronk::planner {
namespace {

const std::string kDir = PRONK_PLANNER_CONFIG_DIR;

void expectPeriodicFeasible(const SolveResult& r) {
  ASSERT_TRUE(r.success) << r.plan.solver.status;
  EXPECT_EQ(r.plan.solver.status, "converged");
  EXPECT_LE(r.plan.solver.constraint_violation, 1e-6);
  const Plan& p = r.plan;
  ASSERT_EQ(static_cast<int>(p.x.size()), p.N + 1);
  EXPECT_NEAR(p.x[0][0], 0.0, 1e-12);
  EXPECT_NEAR(p.x[0][4], 0.0, 1e-9);  // apex
  for (int i = 1; i < 6; ++i) EXPECT_NEAR(p.x[p.N][i], p.x[0][i], 1e-6) << "state " << i;
  EXPECT_GT(p.distance_m, 0.0);
  EXPECT_GE(p.h, 0.001 - 1e-9);
  EXPECT_LE(p.h, 0.01 + 1e-9);
  // Touchdown and take-off manifolds.
  const double l = p.params.l_virt_m, th = p.params.theta_virt_rad;
  EXPECT_NEAR(p.x[p.n_td][1], l * std::cos(th), 1e-6);
  const double virt = 0.5 * (p.foot_x_hind_m + p.foot_x_front_m);
  EXPECT_NEAR(virt, p.x[p.n_td][0] + l * std::sin(th), 1e-6);
  EXPECT_NEAR(std::hypot(p.x[p.n_to][0] - virt, p.x[p.n_to][1]), l, 1e-6);
  // Flight torques are zero, stance joint angles present.
  EXPECT_EQ(p.u[0][0], 0.0);
  EXPECT_TRUE(p.joint_angles[p.n_td].has_value());
  EXPECT_FALSE(p.joint_angles[0].has_value());
  EXPECT_NEAR(p.cot, p.energy_J / (p.params.m_kg * p.params.g_mps2 * p.distance_m), 1e-12);
  EXPECT_NO_THROW(p.validate());
}

TEST(PlannerSolve, ElasticIsCheaperThanStiff) {
  const SolveResult elastic = solvePlan(loadPlannerConfig(kDir + "/elastic.yaml"));
  expectPeriodicFeasible(elastic);
  const SolveResult stiff = solvePlan(loadPlannerConfig(kDir + "/stiff.yaml"));
  expectPeriodicFeasible(stiff);
  EXPECT_LT(elastic.plan.cot, stiff.plan.cot);
  EXPECT_GT(elastic.plan.cot, 0.0);
  std::printf("elastic CoT %.4f (%.2f s, %d it), stiff CoT %.4f (%.2f s, %d it)\n",
              elastic.plan.cot, elastic.plan.solver.wall_s, elastic.plan.solver.iterations,
              stiff.plan.cot, stiff.plan.solver.wall_s, stiff.plan.solver.iterations);
}

TEST(PlannerSolve, PrimalDualWarmStartFollowsThetaInFewIterations) {
  PlannerConfig cfg = loadPlannerConfig(kDir + "/elastic.yaml");
  const SolveResult cold = solvePlan(cfg);
  expectPeriodicFeasible(cold);
  ASSERT_EQ(static_cast<int>(cold.state.x.size()), static_cast<int>(cold.state.z_L.size()));
  cfg.model.theta_virt_rad += M_PI / 180.0;
  const SolveResult warm = solvePlan(cfg, cold);
  expectPeriodicFeasible(warm);  // also checks the touchdown height of the new angle
  EXPECT_NEAR(warm.plan.params.theta_virt_rad, cfg.model.theta_virt_rad, 1e-15);
  EXPECT_LT(warm.plan.solver.iterations, cold.plan.solver.iterations / 2);
  // Same branch: a 1 deg step moves the CoT by a few per cent, not onto another family.
  EXPECT_NEAR(warm.plan.cot, cold.plan.cot, 0.1 * cold.plan.cot);
  std::printf("cold %d it, CoT %.5f; +1 deg primal-dual warm %d it, CoT %.5f\n",
              cold.plan.solver.iterations, cold.plan.cot, warm.plan.solver.iterations,
              warm.plan.cot);
}

TEST(PlannerConfigLoad, ShippedCasesLoad) {
  const PlannerConfig e = loadPlannerConfig(kDir + "/elastic.yaml");
  const PlannerConfig s = loadPlannerConfig(kDir + "/stiff.yaml");
  EXPECT_EQ(e.case_name, "elastic");
  EXPECT_DOUBLE_EQ(e.model.k_Nm_per_rad[1], 100.0);
  EXPECT_DOUBLE_EQ(s.model.k_Nm_per_rad[1], 0.0);
  EXPECT_NEAR(e.model.theta0_rad[0], M_PI / 4, 1e-12);
  EXPECT_NEAR(e.model.theta0_rad[1], -M_PI / 2, 1e-12);
  EXPECT_NEAR(e.model.theta_virt_rad, 13.0 * M_PI / 180.0, 1e-12);
  EXPECT_EQ(e.N, 150);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(PlannerConfigLoad, RejectsUnknownMissingAndOutOfRangeKeys) {
  const std::string base = readFile(kDir + "/elastic.yaml");
  auto expectError = [&](const std::string& text, const std::string& key) {
    try {
      parsePlannerConfig(text);
      ADD_FAILURE() << "accepted config, expected error naming " << key;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  std::string t = base;
  t.replace(t.find("  m_kg:"), 7, "  mass_kg: 1.0\n  m_kg:");
  expectError(t, "model.mass_kg");
  t = base;
  t.replace(t.find("  m_kg:"), 7, "  mass_kg:");
  expectError(t, "model.m_kg");
  t = base;
  t.replace(t.find("  J_kgm2: 0.103"), 14, "  J_kgm2: -1");
  expectError(t, "model.J_kgm2");
  t = base;
  t.replace(t.find("k_Nm_per_rad: [100.0"), 20, "k_Nm_per_rad: [-5.0");
  expectError(t, "model.k_Nm_per_rad");
  t = base;
  t.replace(t.find("h_s: [0.001, 0.01]"), 18, "h_s: [0.01, 0.001]");
  expectError(t, "bounds.h_s");
  t = base;
  t.replace(t.find("  g_mps2: 9.81\n"), 15, "");
  expectError(t, "model.g_mps2");
  // The optional sweep section (stiff.yaml has none): strict too.
  const std::string stiff = readFile(kDir + "/stiff.yaml");
  EXPECT_EQ(parsePlannerConfig(stiff).sweep.seed_every, std::vector<int>{2});
  const PlannerConfig two =
      parsePlannerConfig(stiff + "\nsweep:\n  seed_every: [3, 1]\n  workers: [1, 2]\n");
  EXPECT_EQ(two.sweep.seed_every, (std::vector<int>{3, 1}));
  EXPECT_EQ(two.sweep.workers, (std::vector<int>{1, 2}));
  expectError(stiff + "\nsweep:\n  seed_every: [0]\n  workers: [1]\n", "sweep.seed_every");
  expectError(stiff + "\nsweep:\n  seed_every: [1.5]\n  workers: [1]\n", "sweep.seed_every");
  expectError(stiff + "\nsweep:\n  seed_every: [2, 1]\n", "sweep.workers");
  expectError(stiff + "\nsweep:\n  lookahead: -1\n", "sweep.lookahead");
  expectError(stiff + "\nsweep:\n  seeds: 3\n", "sweep.seeds");
  const std::string chains =
      stiff +
      "\nsweep:\n  search: chains\n  seeds_deg: [7, 22]\n  up_to_deg: [9, 30]\n"
      "  down_to_deg: [5, 22]\n  seed_group: [0, 1]\n";
  const PlannerConfig listed = parsePlannerConfig(chains);
  EXPECT_EQ(listed.sweep.search, "chains");
  EXPECT_EQ(listed.sweep.seeds_deg, (std::vector<double>{7.0, 22.0}));
  EXPECT_EQ(listed.sweep.up_to_deg, (std::vector<double>{9.0, 30.0}));
  EXPECT_EQ(listed.sweep.down_to_deg, (std::vector<double>{5.0, 22.0}));
  EXPECT_EQ(listed.sweep.seed_group, (std::vector<int>{0, 1}));
  expectError(stiff + "\nsweep:\n  search: some\n", "sweep.search");
  std::string bad = chains;
  bad.replace(bad.find("[7, 22]"), 7, "[7, 60]");
  expectError(bad, "sweep.seeds_deg");
  bad = chains;
  bad.replace(bad.find("[0, 1]"), 6, "[0]");
  expectError(bad, "sweep.seed_group");
  bad = chains;
  bad.replace(bad.find("[0, 1]"), 6, "[0, -1]");
  expectError(bad, "sweep.seed_group");
  bad = chains;
  bad.replace(bad.find("[9, 30]"), 7, "[6, 30]");
  expectError(bad, "sweep.up_to_deg[0]");
  bad = chains;
  bad.replace(bad.find("[5, 22]"), 7, "[5, 23]");
  expectError(bad, "sweep.down_to_deg[1]");
}

}  // namespace
}  // namespace pronk::planner

namespace pronk::planner {
namespace {

// The resolved config (every key) reads back to the same config; --set goes through the field
// list (archive_yaml.hpp).
TEST(PlannerConfigArchive, ShippedCasesRoundTripAndOverride) {
  for (const char* f : {"elastic.yaml", "elastic_sweep.yaml", "stiff.yaml"}) {
    const PlannerConfig c = loadPlannerConfig(kDir + "/" + f);
    const std::string text = plannerConfigYaml(c);
    const PlannerConfig back = parsePlannerConfig(text, f);
    EXPECT_EQ(plannerConfigYaml(back), text) << f;
    EXPECT_EQ(back.model.theta_virt_rad, c.model.theta_virt_rad) << f;
    EXPECT_EQ(back.model.theta0_rad, c.model.theta0_rad) << f;
    EXPECT_EQ(back.bounds.h_s.lo, c.bounds.h_s.lo) << f;
    EXPECT_EQ(back.sweep.workers, c.sweep.workers) << f;
  }
  const PlannerConfig o =
      loadPlannerConfig(kDir + "/elastic.yaml",
                        {"solver.max_iter=500", "model.theta_virt_deg=20", "bounds.h_s[0]=0.002"});
  EXPECT_EQ(o.solver.max_iter, 500);
  EXPECT_EQ(o.model.theta_virt_rad, 20.0 * M_PI / 180.0);
  EXPECT_EQ(o.bounds.h_s.lo, 0.002);
  auto error = [&](const std::string& set) {
    try {
      loadPlannerConfig(kDir + "/elastic.yaml", {set});
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(
      error("solver.max_iter=0").find("solver.max_iter: expected an integer in [1, 100000], got 0"),
      std::string::npos);
  EXPECT_NE(error("solver.max_itr=3").find("unknown key solver.max_itr"), std::string::npos);
  EXPECT_NE(
      error("model.theta_virt_deg=60").find("model.theta_virt_deg: expected a number in [1, 45]"),
      std::string::npos);
  EXPECT_NE(error("grid.n_td=120").find("grid: need 0 < n_td < n_to < N"), std::string::npos);
}

}  // namespace
}  // namespace pronk::planner
