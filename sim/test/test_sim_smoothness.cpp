// Smoothness probe of the stride map (docs/sim.md "Smoothness"): the learner linearises
// the map stance torques -> the 18 outputs (6 sagittal states at 3 instances), so along a
// fixed direction the outputs must change smoothly. Public API only.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "test_util.hpp"

using namespace pronk;
using namespace pronk::sim;
using namespace pronk::sim::testing;

namespace {

std::vector<double> stackedOutputs(const EpisodeResult& r) {
  std::vector<double> y;
  for (const auto& o : r.outputs) y.insert(y.end(), o.begin(), o.end());
  return y;
}

double maxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

/// 20 steps of `step_Nm` along a fixed-seed random direction of the stance torques of the
/// elastic example plan (max-norm 1 per node and input); returns (largest second
/// difference, median first difference), infinity norm over the 18 outputs.
std::pair<double, double> probe(double step_Nm) {
  const SimConfig cfg = defaultConfig();
  Simulator sim(cfg);
  const Plan plan = readPlanFile(PRONK_SIM_SOURCE_DIR "/../planner/examples/elastic_plan.json");
  EpisodeRequest base =
      Simulator::requestFromPlan(plan, {75, 100, plan.N}, plan.strideTime() - plan.t[0]);
  base.kp = cfg.kp_default;
  base.kd = cfg.kd_default;
  base.sample_rate_hz = 0.0;
  std::mt19937 rng(19);
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<std::array<double, kNumSagittalInputs>> dir(base.feedforward.nominal_Nm.size());
  double dmax = 0.0;
  for (int k = plan.n_td; k < plan.n_to; ++k)
    for (double& d : dir[static_cast<std::size_t>(k)]) {
      d = N(rng);
      dmax = std::max(dmax, std::abs(d));
    }
  std::vector<std::vector<double>> Y;
  for (int i = 0; i <= 20; ++i) {
    EpisodeRequest r = base;
    for (std::size_t k = 0; k < dir.size(); ++k)
      for (int j = 0; j < kNumSagittalInputs; ++j)
        r.feedforward.nominal_Nm[k][j] += i * step_Nm * dir[k][j] / dmax;
    const EpisodeResult res = sim.run(r);
    EXPECT_EQ(res.status, Status::kOk) << res.reason;
    Y.push_back(stackedOutputs(res));
    EXPECT_EQ(Y.back().size(), 18u);
  }
  // Determinism: the unperturbed run again, bit-identical.
  EXPECT_EQ(stackedOutputs(sim.run(base)), Y[0]);
  std::vector<double> d1;
  double d2max = 0.0;
  for (std::size_t i = 0; i + 1 < Y.size(); ++i) {
    std::vector<double> a(18), b(18);
    for (int k = 0; k < 18; ++k) a[k] = Y[i + 1][k] - Y[i][k];
    d1.push_back(maxAbs(a));
    if (i + 2 < Y.size()) {
      for (int k = 0; k < 18; ++k) b[k] = Y[i + 2][k] - 2.0 * Y[i + 1][k] + Y[i][k];
      d2max = std::max(d2max, maxAbs(b));
    }
  }
  std::sort(d1.begin(), d1.end());
  std::printf("probe step %g N m: largest second difference %.3e, median first difference %.3e\n",
              step_Nm, d2max, d1[d1.size() / 2]);
  return {d2max, d1[d1.size() / 2]};
}

}  // namespace

TEST(SimSmoothness, StrideMapIsSmoothForMilliNewtonMetreSteps) {
  const auto [d2, d1] = probe(1e-3);
  RecordProperty("second_difference", std::to_string(d2));
  RecordProperty("median_first_difference", std::to_string(d1));
  EXPECT_GT(d1, 0.0) << "the outputs must depend on the stance torques";
  EXPECT_LT(d2, 0.5 * d1) << "largest second difference " << d2 << " vs median first " << d1;
}

TEST(SimSmoothness, StrideMapIsSmoothForCentiNewtonMetreSteps) {
  const auto [d2, d1] = probe(1e-2);
  EXPECT_GT(d1, 0.0);
  EXPECT_LT(d2, 0.5 * d1) << "largest second difference " << d2 << " vs median first " << d1;
}
