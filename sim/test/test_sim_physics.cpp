// Physics validation of the full-order plant (each test can catch a sign error).
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "test_util.hpp"

namespace pronk::sim {
namespace {
using testing::airborneState;
using testing::defaultConfig;
using testing::losslessConfig;

constexpr double kG = 9.81;

JointArray someJointOffsets() {
  JointArray dq{};
  for (int i = 0; i < kNumJoints; ++i) dq[i] = 0.05 * ((i % 3) - 1) + 0.02 * (i % 4);
  return dq;
}
JointArray someJointRates() {
  JointArray qd{};
  for (int i = 0; i < kNumJoints; ++i) qd[i] = 1.5 * std::sin(1.0 + i);
  return qd;
}

/// Fixed-step config with one step everywhere (flight and stance).
SimConfig withStep(SimConfig c, double step_s) {
  c.integrator.fixed_step_s = step_s;
  c.integrator.stance_step_s = step_s;
  return c;
}

TEST(SimPhysics, FreeFallConservesEnergy) {
  // ROS2 (fast.yaml): drift 7.8e-3 / 2.0e-3 / 5e-4 J at 1 / 0.5 / 0.25 ms without the
  // springs in the implicit part; with them 0.14 / 0.023 / 3.2e-3 J. Runs on the default.
  Simulator sim(withStep(losslessConfig(), 2.5e-4));
  EpisodeRequest r;
  r.continue_from = airborneState(sim, 2.0, someJointOffsets(), someJointRates());
  r.duration_s = 0.3;  // stays airborne (drop of ~0.6 m from z = 2)
  const double e0 = sim.mechanicalEnergy(r.continue_from);
  EpisodeResult res = sim.run(r);
  ASSERT_EQ(res.status, Status::kOk) << res.reason;
  EXPECT_TRUE(res.touchdown_times_s.empty());
  const double e1 = sim.mechanicalEnergy(res.final_full_state);
  EXPECT_NEAR(e1, e0, 5e-3) << "E0 " << e0;  // ~1e-5 of E0
  EXPECT_EQ(res.motor_work_J, 0.0);
  EXPECT_NEAR(res.passive_work_J, 0.0, 1e-9);
  // Centre of mass falls ballistically: zd(t) of the trunk oscillates with the
  // legs, but the energy check above covers the gravity sign; check the fall distance roughly.
  EXPECT_LT(res.final_state[1], 2.0 - 0.5 * kG * 0.09 * 0.5);
}

/// Largest difference of the final states of a 0.1 s flight (legs swinging on their
/// springs) at one scheme and step against a 1/16 step run of the same scheme.
double flightError(IntegratorConfig::Scheme scheme, double step_s) {
  SimConfig c = defaultConfig();
  c.integrator.scheme = scheme;
  std::vector<double> y[2];
  for (int k = 0; k < 2; ++k) {
    Simulator sim(withStep(c, k == 0 ? step_s : step_s / 16.0));
    EpisodeRequest r;
    r.continue_from = airborneState(sim, 2.0, someJointOffsets(), someJointRates());
    r.duration_s = 0.1;
    const EpisodeResult res = sim.run(r);
    EXPECT_EQ(res.status, Status::kOk) << res.reason;
    y[k] = res.final_full_state;
  }
  double e = 0.0;
  for (std::size_t i = 0; i < y[0].size(); ++i) e = std::max(e, std::abs(y[0][i] - y[1][i]));
  return e;
}

TEST(SimFixedStep, Ros34pw2IsThirdOrderAndRos2SecondOrder) {
  // Halving the step divides the error by ~2^p: a wrong ROS34PW2 coefficient drops p to <= 2.
  using S = IntegratorConfig::Scheme;
  const double r2 = flightError(S::kRos2, 1e-3) / flightError(S::kRos2, 5e-4);
  const double r4 = flightError(S::kRos34pw2, 1e-3) / flightError(S::kRos34pw2, 5e-4);
  EXPECT_GT(r2, 3.0);
  EXPECT_LT(r2, 5.5);
  EXPECT_GT(r4, 6.0) << "ROS2 ratio " << r2;
  EXPECT_LT(flightError(S::kRos34pw2, 1e-3), 0.1 * flightError(S::kRos2, 1e-3));
}

TEST(SimPhysics, PowerBalanceWithMotorsAndDamping) {
  SimConfig cfg = defaultConfig();
  cfg.joints.damping_Nms_per_rad = 0.2;
  cfg.joints.friction_Nm = 0.3;
  Simulator sim(withStep(cfg, 2.5e-4));
  EpisodeRequest r;
  r.continue_from = airborneState(sim, 2.0, someJointOffsets(), someJointRates());
  r.duration_s = 0.3;
  for (int i = 0; i < kNumJoints; ++i) {
    r.kp[i] = 20.0;
    r.kd[i] = 0.5;
  }
  r.feedforward.nominal_dt_s = 0.05;
  for (int k = 0; k < 6; ++k) r.feedforward.nominal_Nm.push_back({2.0 * k - 5, 3.0, -4.0 + k, 1.0});
  const double e0 = sim.mechanicalEnergy(r.continue_from);
  EpisodeResult res = sim.run(r);
  ASSERT_EQ(res.status, Status::kOk) << res.reason;
  const double e1 = sim.mechanicalEnergy(res.final_full_state);
  EXPECT_GT(std::abs(res.motor_work_J), 0.1) << "motors must do work in this test";
  EXPECT_LT(res.passive_work_J, -0.01) << "damping and friction only dissipate";
  EXPECT_GE(res.energy_J, std::abs(res.motor_work_J));
  EXPECT_NEAR(e1 - e0, res.motor_work_J + res.passive_work_J, 5e-3)
      << "dE " << e1 - e0 << " motor " << res.motor_work_J << " passive " << res.passive_work_J;
}

TEST(SimPhysics, PowerBalanceThroughContact) {
  // Stiff regularised friction at impact: the work quadratures and the state
  // agree to ~5 % at the default tolerances and converge with the step size
  // (docs/sim.md); check the balance at tight settings.
  SimConfig cfg = defaultConfig();
  cfg.integrator.rtol = 1e-6;
  cfg.integrator.max_step_s = 1e-4;
  Simulator sim(withStep(cfg, 1e-4));
  EpisodeRequest r;
  r.initial = {0.0, 0.40, 0.0, 0.5, 0.0, 0.0};
  r.duration_s = 0.5;
  r.kp = sim.config().kp_default;
  r.kd = sim.config().kd_default;
  EpisodeRequest r0 = r;
  r0.duration_s = 1e-4;
  const double e0 = sim.mechanicalEnergy(sim.run(r0).final_full_state);  // state at t ~ 0
  r.continue_from = sim.run(r0).final_full_state;
  EpisodeResult res = sim.run(r);
  ASSERT_EQ(res.status, Status::kOk) << res.reason;
  ASSERT_FALSE(res.touchdown_times_s.empty());
  const double e1 = sim.mechanicalEnergy(res.final_full_state);
  EXPECT_LT(e1, e0);
  EXPECT_NEAR(e1 - e0, res.motor_work_J + res.passive_work_J, 0.01 + 0.02 * std::abs(e1 - e0))
      << "motor " << res.motor_work_J << " passive " << res.passive_work_J;
}

TEST(SimPhysics, DampedEnergyDecaysMonotonically) {
  SimConfig cfg = losslessConfig();
  cfg.joints.damping_Nms_per_rad = 0.1;
  Simulator sim(cfg);
  std::vector<double> y = airborneState(sim, 3.0, someJointOffsets(), someJointRates());
  double e_prev = sim.mechanicalEnergy(y);
  const double e_start = e_prev;
  for (int k = 0; k < 15; ++k) {
    EpisodeRequest r;
    r.continue_from = y;
    r.duration_s = 0.02;
    r.sample_rate_hz = 0;
    EpisodeResult res = sim.run(r);
    ASSERT_EQ(res.status, Status::kOk) << res.reason;
    y = res.final_full_state;
    const double e = sim.mechanicalEnergy(y);
    EXPECT_LE(e, e_prev + 1e-5) << "step " << k;
    EXPECT_LE(res.passive_work_J, 0.0);
    e_prev = e;
  }
  EXPECT_LT(e_prev, e_start - 0.05);
}

TEST(SimPhysics, PassiveStandingHoldsItsWeight) {
  // Thesis design criterion: 50 Nm/rad springs carry the robot with zero
  // thigh/calf motor torque (hips held by the default PD, Kp 60 / Kd 1).
  Simulator sim(defaultConfig());
  EpisodeRequest r;
  r.initial = {0.0, 0.321, 0.0, 0.0, 0.0, 0.0};
  r.duration_s = 5.0;
  r.kp = sim.config().kp_default;
  r.kd = sim.config().kd_default;
  EpisodeResult res = sim.run(r);
  ASSERT_EQ(res.status, Status::kOk) << res.reason;
  double z_min = 1e9, fz_sum = 0.0;
  int n = 0;
  for (const auto& s : res.trajectory) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      EXPECT_EQ(s.tau_motor[jointIndex(leg, kThigh)], 0.0);
      EXPECT_EQ(s.tau_motor[jointIndex(leg, kCalf)], 0.0);
    }
    if (s.t_s < 1.0) continue;
    z_min = std::min(z_min, s.sagittal[1]);
    for (int leg = 0; leg < kNumLegs; ++leg) fz_sum += s.foot_force_z_N[leg];
    ++n;
  }
  EXPECT_GT(z_min, 0.28) << "base must stay above 0.28 m for t in [1, 5] s";
  EXPECT_LT(std::abs(res.final_state[2]), 0.1);
  // Mean vertical contact force over the last 4 s equals m g.
  const double m = sim.totalMass();
  EXPECT_NEAR(fz_sum / n, m * kG, 0.01 * m * kG);
  // And nearly at rest at the end: instantaneous force within 3 %.
  const auto& last = res.trajectory.back();
  const double fz_last =
      std::accumulate(last.foot_force_z_N.begin(), last.foot_force_z_N.end(), 0.0);
  EXPECT_NEAR(fz_last, m * kG, 0.03 * m * kG);
}

TEST(SimPhysics, SymmetricPronkHasNoRollOrYawDrift) {
  Simulator sim(defaultConfig());
  const Plan plan = syntheticPronkPlan();
  EpisodeRequest r = Simulator::requestFromPlan(plan, {75, 100, 150}, plan.strideTime());
  r.kp = sim.config().kp_default;
  r.kd = sim.config().kd_default;
  EpisodeResult res = sim.run(r);
  ASSERT_EQ(res.status, Status::kOk) << res.reason;
  ASSERT_EQ(res.outputs.size(), 3u);
  ASSERT_FALSE(res.touchdown_times_s.empty());
  ASSERT_FALSE(res.takeoff_times_s.empty());
  double roll = 0, yaw = 0, y = 0;
  for (const auto& s : res.trajectory) {
    roll = std::max(roll, std::abs(s.roll_rad));
    yaw = std::max(yaw, std::abs(s.yaw_rad));
    y = std::max(y, std::abs(s.y_m));
  }
  EXPECT_LT(roll, 0.01);
  EXPECT_LT(yaw, 0.01);
  EXPECT_LT(y, 0.005);
  // Touchdown from the apex happens when the feet reach the ground: z0 - (l_virt + r).
  const double drop = 0.36 - (0.213 * std::sqrt(2.0) + 0.02);
  EXPECT_NEAR(res.touchdown_times_s[0], std::sqrt(2.0 * drop / kG), 3e-3);
  EXPECT_GT(res.energy_J, 0.0);
  EXPECT_GT(res.distance_m, 0.0);
  EXPECT_NEAR(res.cot, res.energy_J / (sim.totalMass() * kG * res.distance_m), 1e-12);
}

TEST(SimPhysics, DeterministicBitIdentical) {
  const Plan plan = syntheticPronkPlan();
  EpisodeRequest r = Simulator::requestFromPlan(plan, {75, 100, 150}, plan.strideTime());
  Simulator a(defaultConfig()), b(defaultConfig());
  EpisodeResult ra = a.run(r), rb = b.run(r), ra2 = a.run(r);
  ASSERT_EQ(ra.status, Status::kOk);
  for (const EpisodeResult* o : {&rb, &ra2}) {
    ASSERT_EQ(ra.trajectory.size(), o->trajectory.size());
    EXPECT_EQ(ra.final_full_state, o->final_full_state);
    EXPECT_EQ(ra.rhs_evals, o->rhs_evals);
    EXPECT_EQ(ra.energy_J, o->energy_J);
    for (std::size_t i = 0; i < ra.outputs.size(); ++i) EXPECT_EQ(ra.outputs[i], o->outputs[i]);
    for (std::size_t i = 0; i < ra.trajectory.size(); ++i)
      EXPECT_EQ(ra.trajectory[i].q, o->trajectory[i].q);
  }
}

TEST(SimPhysics, ContinuationEqualsOneLongRunClosely) {
  // Two strides with continue_from vs one run: the restart changes the step sequence
  // only (here: nothing but the restart, one uniform step), so the states agree closely.
  Simulator sim(withStep(defaultConfig(), 5e-4));
  const Plan plan = syntheticPronkPlan();
  EpisodeRequest r = Simulator::requestFromPlan(plan, {150}, plan.strideTime());
  r.feedforward.nominal_Nm.clear();  // passive hops: no time-dependent input
  r.feedforward.nominal_dt_s = 0.0;
  r.kp = sim.config().kp_default;
  r.kd = sim.config().kd_default;
  EpisodeRequest half = r;
  half.duration_s = 0.2;
  half.output_times_s.clear();
  EpisodeResult h1 = sim.run(half);
  half.continue_from = h1.final_full_state;
  EpisodeResult h2 = sim.run(half);
  EpisodeRequest full = r;
  full.duration_s = 0.4;
  full.output_times_s.clear();
  EpisodeResult f = sim.run(full);
  ASSERT_EQ(h2.status, Status::kOk);
  ASSERT_EQ(f.status, Status::kOk);
  for (int k = 0; k < 6; ++k)
    EXPECT_NEAR(h2.final_state[k], f.final_state[k], k < 3 ? 5e-3 : 0.1) << k;
}

TEST(SimPhysics, ZeroOrderHoldControlMatchesContinuous) {
  SimConfig cfg = defaultConfig();
  const Plan plan = syntheticPronkPlan();
  EpisodeRequest r = Simulator::requestFromPlan(plan, {75, 100, 150}, plan.strideTime());
  r.kp = cfg.kp_default;
  r.kd = cfg.kd_default;
  Simulator cont(cfg);
  cfg.control.rate_hz = 1000;
  Simulator zoh(cfg);
  EpisodeResult a = cont.run(r), b = zoh.run(r);
  ASSERT_EQ(b.status, Status::kOk) << b.reason;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.final_state[k], b.final_state[k], 0.01) << k;
  EXPECT_GT(b.rhs_evals, 0);
}

TEST(SimPhysics, RoughTerrainEpisodeRunsAndDependsOnSeed) {
  SimConfig cfg = loadSimConfig(PRONK_SIM_SOURCE_DIR "/config/rough.yaml");
  const Plan plan = syntheticPronkPlan();
  EpisodeRequest r = Simulator::requestFromPlan(plan, {150}, plan.strideTime());
  r.initial[0] = 1.0;  // start over the rough part
  r.kp = cfg.kp_default;
  r.kd = cfg.kd_default;
  Simulator a(cfg);
  cfg.terrain.seed = 99;
  Simulator b(cfg);
  EpisodeResult ra = a.run(r), rb = b.run(r);
  ASSERT_EQ(ra.status, Status::kOk) << ra.reason;
  ASSERT_EQ(rb.status, Status::kOk) << rb.reason;
  EXPECT_GT(std::abs(ra.final_state[1] - rb.final_state[1]) +
                std::abs(ra.final_state[2] - rb.final_state[2]),
            1e-4);
}

TEST(SimPhysics, FallIsReportedNotThrown) {
  SimConfig cfg = defaultConfig();
  for (double& k : cfg.joints.spring_k_Nm_per_rad) k = 0.0;  // no springs, no PD: collapses
  Simulator sim(cfg);
  EpisodeRequest r;
  r.initial = {0.0, 0.33, 0.0, 0.0, 0.0, 0.0};
  r.duration_s = 3.0;
  EpisodeResult res = sim.run(r);
  EXPECT_EQ(res.status, Status::kFell);
  EXPECT_NE(res.reason.find("fall."), std::string::npos) << res.reason;
  EXPECT_LT(res.t_end_s, 3.0);
  EXPECT_FALSE(res.final_full_state.empty());
}

}  // namespace
}  // namespace pronk::sim
