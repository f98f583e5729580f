// Continuous (no-reset) learning on the real plant (sim/config/ego_real.yaml, ROS34PW2) with the
// default continuous config: 110 strides from standstill on flat and rough terrain (seeds 1-5)
// without a fall, learning, with the feedforward within the actuator limits (issue 21 goal 4),
// and the same run for a 1-ulp change of the plant (the ROS2 plant before was chaotic there).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <string>

#include "pronk/common/plan.hpp"
#include "pronk/learner/config.hpp"
#include "pronk/learner/learning.hpp"
#include "pronk/learner/sim_plant.hpp"

namespace pronk::learner {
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

// One identification for every run below (H depends on the plan, the config and the plant).
struct Identified {
  ContinuousSetup s;
  FilcProblem problem;
  LiftedModel model;
  explicit Identified(ContinuousSetup setup)
      : s(std::move(setup)), problem(s.plan, s.cfg), model([&] {
          auto ident = makeSimEpisodicPlant(s.sim_cfg, 2);
          return identifyLiftedModel(problem, *ident);
        }()) {}
  ContinuousOutcome run(const sim::SimConfig& plant_cfg, int strides) const {
    SimContinuousPlant plant(plant_cfg);
    ContinuousOptions opt;
    opt.iterations = strides;
    opt.record_trajectory = false;
    opt.actuator_limit_Nm = sagittalTorqueLimits(plant_cfg.joints.torque_limit_Nm);
    return runContinuous(problem, model, plant, opt);
  }
};

TEST(ContinuousLearning, DefaultConfigLearnsOnFlatAndRoughTerrainWithoutFalling) {
  const Identified id(defaultSetup());
  ASSERT_EQ(id.s.cfg.output_point, "com");
  // feedforward_limit: project: every update stays within the sagittal motor limits.
  ASSERT_EQ(id.s.cfg.feedforward_limit, FilcConfig::FeedforwardLimit::kProject);
  const SagittalLimits lim = sagittalTorqueLimits(id.s.sim_cfg.joints.torque_limit_Nm);
  for (int seed = 0; seed <= 5; ++seed) {  // 0 = flat
    sim::SimConfig c = id.s.sim_cfg;
    c.terrain.type = seed == 0 ? sim::TerrainConfig::Type::kFlat : sim::TerrainConfig::Type::kRough;
    c.terrain.seed = seed == 0 ? 1 : seed;
    c.terrain.amplitude_m = 0.02;
    const std::string name = seed == 0 ? "flat" : "rough seed " + std::to_string(seed);
    const ContinuousOutcome out = id.run(c, 110);
    ASSERT_EQ(out.falls, 0) << name << ": " << out.history.back().plant_status;
    ASSERT_EQ(out.history.size(), 110u) << name << " stopped early";
    EXPECT_EQ(out.status, LearnStatus::kCompleted) << name;
    // It learns: measured last-10 / first-10 MAE 0.62-0.75 on these six runs (docs/learner.md;
    // without learning the ratio is ~1). The goal of 0.5 is not reached (the docs say why).
    const double first = meanMae(out.history, 0, 10), last = meanMae(out.history, 100, 110);
    EXPECT_LT(last, 0.85 * first) << name << ": first 10 " << first << ", last 10 " << last;
    // It moves forward (6.0-9.5 m measured; the plan covers 0.43 m per stride).
    EXPECT_GT(out.distance_m, 2.0) << name;
    for (const auto& r : out.history)
      for (int i = 0; i < kNumSagittalInputs; ++i)
        EXPECT_LE(r.ff_peak_Nm[i], lim[i] + 1e-6) << name << " stride " << r.iteration;
    std::printf("%-12s first 10 %.4f, last 10 %.4f, ratio %.3f, distance %.2f m\n", name.c_str(),
                first, last, last / first, out.distance_m);
  }
}

TEST(ContinuousLearning, RunIsTheSameForAOneUlpChangeOfThePlant) {
  // On ego_real with ROS2 (before issue 21) 1 ulp of g changed a 110-stride run entirely (falls,
  // distance, even the first-10 MAE); with ROS34PW2 the error stays at rounding level (measured
  // 3.2e-14; with ego_real.yaml switched back to ROS2 this test fails with 0.012).
  const Identified id(defaultSetup());
  sim::SimConfig nudged = id.s.sim_cfg;
  nudged.gravity_mps2 = std::nextafter(nudged.gravity_mps2, 100.0);
  const ContinuousOutcome a = id.run(id.s.sim_cfg, 60), b = id.run(nudged, 60);
  ASSERT_EQ(a.falls, 0);
  ASSERT_EQ(b.falls, 0);
  ASSERT_EQ(a.history.size(), b.history.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.history.size(); ++i)
    worst = std::max(worst, std::abs(a.history[i].mae - b.history[i].mae));
  EXPECT_LT(worst, 1e-4) << "largest MAE difference over 60 strides";
  EXPECT_LT(std::abs(a.distance_m - b.distance_m), 1e-3);
  std::printf("largest MAE difference %.3g, distance %.6f vs %.6f m\n", worst, a.distance_m,
              b.distance_m);
}

TEST(ContinuousLearning, ActuatorLimitKeepsTheFeedforwardWithinTheLimits) {
  ContinuousSetup s = defaultSetup();
  ASSERT_EQ(s.cfg.feedforward_limit, FilcConfig::FeedforwardLimit::kProject);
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
}  // namespace pronk::learner
