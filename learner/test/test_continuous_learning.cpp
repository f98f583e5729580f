// Continuous (no-reset) learning on the real plant with the default continuous config: a short
// run (40 strides, ~1 s) that must learn with the feedforward within the actuator limits, and
// the projection variant. The 110-stride runs are in docs/learner.md (too slow for CI).
#include <gtest/gtest.h>

#include <cstdio>
#include <numeric>

#include "pronk/common/plan.hpp"
#include "pronk/ilc/config.hpp"
#include "pronk/ilc/learning.hpp"
#include "pronk/ilc/sim_plant.hpp"

namespace pronk::ilc {
namespace {

struct ContinuousSetup {
  Plan plan;
  FilcConfig cfg;
  sim::SimConfig sim_cfg;
};

ContinuousSetup defaultSetup() {
  ContinuousSetup s;
  s.plan = readPlanFile(PRONK_SOURCE_DIR "/planner/examples/elastic_plan.json");
  s.cfg = loadFilcConfig(PRONK_SOURCE_DIR "/learner/config/continuous.yaml");
  s.sim_cfg = sim::loadSimConfig(std::string(PRONK_SOURCE_DIR "/") + s.cfg.sim_config);
  s.sim_cfg.outputs.point = sim::OutputConfig::Point::kCenterOfMass;  // output_point: com
  return s;
}

ContinuousOutcome run(const ContinuousSetup& s, int strides) {
  const FilcProblem problem(s.plan, s.cfg);
  auto ident = makeSimEpisodicPlant(s.sim_cfg, 2);
  const LiftedModel model = identifyLiftedModel(problem, *ident);
  SimContinuousPlant plant(s.sim_cfg);
  ContinuousOptions opt;
  opt.iterations = strides;
  opt.record_trajectory = false;
  opt.actuator_limit_Nm = sagittalTorqueLimits(s.sim_cfg.joints.torque_limit_Nm);
  return runContinuous(problem, model, plant, opt);
}

double meanMae(const std::vector<IterationRecord>& h, std::size_t from, std::size_t to) {
  double sum = 0.0;
  for (std::size_t i = from; i < to; ++i) sum += h[i].mae;
  return sum / static_cast<double>(to - from);
}

TEST(ContinuousLearning, DefaultConfigLearnsFromStandstillWithoutFalling) {
  const ContinuousSetup s = defaultSetup();
  ASSERT_EQ(s.cfg.output_point, "com");
  const ContinuousOutcome out = run(s, 40);
  ASSERT_EQ(out.falls, 0) << out.history.back().plant_status;
  ASSERT_EQ(out.history.size(), 40u);
  EXPECT_EQ(out.status, LearnStatus::kCompleted);
  // Without learning the error stays at the standstill level (the robot does not hop with the
  // plan torques alone on this plant); 110 strides: 0.448 -> 0.392 (docs/learner.md).
  const double first = meanMae(out.history, 0, 10), last = meanMae(out.history, 30, 40);
  EXPECT_LT(last, 0.9 * first) << "first 10 " << first << ", strides 30-39 " << last;
  // No distance bound: on this plant the distance covered is chaotic in the last bits (a
  // rounding-only change of the dynamics moved it from 1.22 m to -0.07 m after 40 strides, a
  // 1e-14 change of g moved 110 strides from 3.14 m to 17.3 m; docs/learner.md), so it would
  // test the compiler, not the learner.
  // feedforward_limit: clip: the plant never receives more than the actuator limits.
  ASSERT_EQ(s.cfg.feedforward_limit, FilcConfig::FeedforwardLimit::kClip);
  const SagittalLimits lim = sagittalTorqueLimits(s.sim_cfg.joints.torque_limit_Nm);
  for (const auto& r : out.history)
    for (int i = 0; i < kNumSagittalInputs; ++i)
      EXPECT_LE(r.ff_peak_Nm[i], lim[i] + 1e-9) << "stride " << r.iteration << " input " << i;
  std::printf("first 10 %.4f, strides 30-39 %.4f, distance %.3f m\n", first, last, out.distance_m);
}

TEST(ContinuousLearning, ActuatorLimitKeepsTheFeedforwardWithinTheLimits) {
  ContinuousSetup s = defaultSetup();
  s.cfg.feedforward_limit = FilcConfig::FeedforwardLimit::kProject;
  const SagittalLimits lim = sagittalTorqueLimits(s.sim_cfg.joints.torque_limit_Nm);
  const ContinuousOutcome out = run(s, 30);
  ASSERT_EQ(out.falls, 0) << out.history.back().plant_status;
  int projected = 0;
  for (const auto& r : out.history) {
    for (int i = 0; i < kNumSagittalInputs; ++i)
      EXPECT_LE(r.ff_peak_Nm[i], lim[i] + 1e-6) << "stride " << r.iteration << " input " << i;
    projected += r.ff_projected > 0 ? 1 : 0;
  }
  EXPECT_GT(projected, 0);  // the limits were active (the plan torques sit at them)
  // Without the projection the hind calf exceeds its 71.1 N m limit within 30 strides.
  s.cfg.feedforward_limit = FilcConfig::FeedforwardLimit::kNone;
  const ContinuousOutcome free = run(s, 30);
  double hind_calf = 0.0;
  for (const auto& r : free.history) hind_calf = std::max(hind_calf, r.ff_peak_Nm[kHindCalf]);
  EXPECT_GT(hind_calf, lim[kHindCalf] + 5.0);
}

}  // namespace
}  // namespace pronk::ilc
