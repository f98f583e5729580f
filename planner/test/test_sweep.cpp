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

// sweep.search "chains": every angle at the nearest angle of the sweep's grid, in list order
// per group; groups numbered with gaps close up.
TEST(SearchSweep, ChainAnglesSitOnTheNearestGridAngle) {
  using Chain = SweepOptions::Chain;
  SweepConfig c;
  c.search = "chains";
  c.seeds_deg = {7.0, 10.4, 22.0, 26.6};
  c.up_to_deg = {9.0, 15.0, 22.0, 30.0};
  c.down_to_deg = {5.0, 8.0, 20.0, 26.6};
  c.seed_group = {0, 0, 3, 3};
  std::vector<double> full;
  for (int d = 5; d <= 30; ++d) full.push_back(d * M_PI / 180.0);
  SweepOptions o = sweepOptions(c, full);
  EXPECT_EQ(o.chains, (std::vector<std::vector<Chain>>{{{2, 4, 0}, {5, 10, 3}},
                                                       {{17, 17, 15}, {22, 25, 22}}}));
  // A short grid: every angle on its nearest end.
  const std::vector<double> shortGrid{12 * M_PI / 180.0, 13 * M_PI / 180.0, 14 * M_PI / 180.0};
  o = sweepOptions(c, shortGrid);
  EXPECT_EQ(o.chains,
            (std::vector<std::vector<Chain>>{{{0, 0, 0}, {0, 2, 0}}, {{2, 2, 2}, {2, 2, 2}}}));
  c.search = "every";
  EXPECT_TRUE(sweepOptions(c, full).chains.empty());
}

// Chain groups run one per process and cold-solve their own seeds: the same plans as in one
// process, every angle converged; an angle no chain reaches gets its own cold solve.
TEST(SearchSweep, ChainGroupsInTwoProcessesGiveTheSamePlans) {
  const PlannerConfig cfg =
      loadPlannerConfig(std::string(PRONK_PLANNER_CONFIG_DIR) + "/elastic.yaml");
  std::vector<double> rad;
  for (int d = 12; d <= 15; ++d) rad.push_back(d * M_PI / 180.0);
  SweepOptions o;
  // 12 -> 13 in one process, 14 alone in the other, 15 deg reached by none.
  o.chains = {{{0, 1, 0}}, {{2, 2, 2}}};
  o.fork = false;
  const SweepOutcome one = searchSweep(cfg, rad, o);
  o.fork = true;
  o.processes = 2;
  const SweepOutcome two = searchSweep(cfg, rad, o);
  expectSamePlans(one, two, "chains, two processes");
  EXPECT_EQ(one.counts.cold_solves, 3);
  EXPECT_EQ(two.counts.cold_solves, 3);
  EXPECT_EQ(one.counts.kept_steps + one.counts.dropped_steps, 1);
  EXPECT_EQ(one.counts.iterations(), two.counts.iterations());
  EXPECT_EQ(one.points[1].path, "c0>1");
  EXPECT_EQ(one.points[3].path, "c3");
}

}  // namespace
}  // namespace pronk::planner
