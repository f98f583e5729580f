// The theta sweep's search (searchSweep): sharing the solves that several seed groups ask for
// (the cold solve at an angle, a continuation step from the same plan) changes no plan, only
// how often it is computed; the forked processes give the same plans as one process.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "pronk/planner/config.hpp"
#include "pronk/planner/sweep.hpp"

#ifndef PRONK_PLANNER_CONFIG_DIR
#error "PRONK_PLANNER_CONFIG_DIR must be defined"
#endif

namespace pronk::planner {
namespace {

void expectSamePlans(const SweepOutcome& a, const SweepOutcome& b, const std::string& what) {
  ASSERT_EQ(a.points.size(), b.points.size()) << what;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const SolveResult& ra = a.points[i].best;
    const SolveResult& rb = b.points[i].best;
    ASSERT_TRUE(ra.success) << what << " angle " << i << ": " << ra.plan.solver.status;
    ASSERT_TRUE(rb.success) << what << " angle " << i << ": " << rb.plan.solver.status;
    // Bit for bit: the same deterministic solves, only shared.
    EXPECT_EQ(ra.plan.cot, rb.plan.cot) << what << " angle " << i;
    EXPECT_EQ(ra.state.x, rb.state.x) << what << " angle " << i;
    EXPECT_EQ(ra.state.lambda, rb.state.lambda) << what << " angle " << i;
    EXPECT_LE(rb.plan.solver.constraint_violation, 1e-6) << what << " angle " << i;
  }
}

TEST(SearchSweep, SharedSolvesGiveTheSamePlansWithFewerIterations) {
  const PlannerConfig cfg =
      loadPlannerConfig(std::string(PRONK_PLANNER_CONFIG_DIR) + "/elastic.yaml");
  std::vector<double> rad;
  for (int d = 12; d <= 14; ++d) rad.push_back(d * M_PI / 180.0);
  SweepOptions o;
  // Two groups that both start with the cold solve at 12 deg and its chain.
  o.seed_every = {1, 2};
  o.workers = {1, 1};
  o.fork = false;
  o.share_solves = false;
  const SweepOutcome apart = searchSweep(cfg, rad, o);
  o.share_solves = true;
  const SweepOutcome shared = searchSweep(cfg, rad, o);
  o.fork = true;
  o.processes = 2;
  const SweepOutcome forked = searchSweep(cfg, rad, o);

  expectSamePlans(apart, shared, "shared");
  expectSamePlans(apart, forked, "shared, two processes");
  // Group 2's seeds (12 and 14 deg) were group 1's too: cold once each.
  EXPECT_EQ(apart.counts.cold_solves, 5);
  EXPECT_EQ(shared.counts.cold_solves, 3);
  EXPECT_GT(shared.counts.shared_solves, 0);
  EXPECT_LT(shared.counts.iterations(), apart.counts.iterations());
  EXPECT_EQ(forked.counts.cold_solves, 3);
}

}  // namespace
}  // namespace pronk::planner
