// Statics of the plant through the public Simulator API only: the size (not just the sign) of
// the parallel springs and of the foot contact. A stiffness off by any factor fails here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pronk/sim/episode.hpp"

namespace pronk::sim {
namespace {

SimConfig defaultConfig() { return loadSimConfig(PRONK_SIM_SOURCE_DIR "/config/default.yaml"); }

JointArray restPosture() {
  JointArray q{};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    q[jointIndex(leg, kHip)] = kRestHipRad;
    q[jointIndex(leg, kThigh)] = kRestThighRad;
    q[jointIndex(leg, kCalf)] = kRestCalfRad;
  }
  return q;
}

// Without gravity, high in the air, a constant motor torque tau on a joint with a parallel
// spring k settles where the spring balances it: q - q_rest = tau / k.
TEST(SimStatics, SpringDeflectionIsTorqueOverStiffness) {
  SimConfig c = defaultConfig();
  c.gravity_mps2 = 0.0;
  Simulator sim(c);
  sim.reset({0.0, 1.0, 0.0, 0.0, 0.0, 0.0});
  JointCommand cmd;
  const JointArray rest = restPosture();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    cmd.tau_ff[jointIndex(leg, kThigh)] = 2.0 + 0.5 * leg;  // Nm: 0.04..0.07 rad at 50 Nm/rad
    cmd.tau_ff[jointIndex(leg, kCalf)] = -3.0 + 0.5 * leg;
  }
  for (int j = 0; j < kNumJoints; ++j) {
    cmd.q_ref[j] = rest[j];
    cmd.kd[j] = 2.0;  // damps the settling only; zero torque at rest
    if (j % kJointsPerLeg == kHip) cmd.kp[j] = 20.0;  // hips have no spring: hold them
  }
  for (int i = 0; i < 300; ++i) ASSERT_TRUE(sim.step(0.01, cmd)) << "t " << 0.01 * i;
  const JointStateOut s = sim.currentState();
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_NEAR(s.qd[j], 0.0, 1e-4) << "joint " << j << " not at rest";
    const double k = c.joints.spring_k_Nm_per_rad[j];
    if (k == 0.0) continue;
    const double tau = cmd.tau_ff[j];
    EXPECT_NEAR(s.q[j] - c.joints.spring_rest_rad[j], tau / k, 1e-5 + 1e-3 * std::abs(tau / k))
        << "joint " << j;
    EXPECT_NEAR(s.tau_motor[j], tau, 1e-3) << "joint " << j;
    // The reported spring torque is the spring law and balances the motor.
    EXPECT_NEAR(s.spring_torque_Nm[j], -k * (s.q[j] - c.joints.spring_rest_rad[j]), 1e-9);
    EXPECT_NEAR(s.spring_torque_Nm[j], -tau, 1e-3) << "joint " << j;
  }
}

// Standing still, the vertical foot forces are the contact law of the penetrations,
// fn = k d^1.5 (Hunt-Crossley at rest), and the four forces carry m g.
TEST(SimStatics, StandingFootForcesFollowTheContactLaw) {
  const SimConfig c = defaultConfig();
  Simulator sim(c);
  EpisodeRequest r;
  r.initial = {0.0, 0.321, 0.0, 0.0, 0.0, 0.0};
  r.duration_s = 4.0;
  r.kp = c.kp_default;
  r.kd = c.kd_default;
  for (int j = 0; j < kNumJoints; ++j) r.kd[j] = std::max(r.kd[j], 1.0);  // settle faster
  const EpisodeResult res = sim.run(r);
  ASSERT_EQ(res.status, Status::kOk) << res.reason;
  const TrajectorySample& last = res.trajectory.back();
  const auto feet = sim.footPositions(last.sagittal, last.q);
  // footPositions() takes the sagittal state (no roll): the body's small residual roll shifts
  // load between left and right feet, so compare per front / rear pair (roll cancels to first
  // order): sum of forces = k * sum of d^1.5.
  double fz = 0.0, measured[2] = {0.0, 0.0}, law[2] = {0.0, 0.0};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double ground = sim.terrainHeight(feet[leg][0], feet[leg][1]);
    const double d = c.contact.foot_radius_m - (feet[leg][2] - ground);
    ASSERT_GT(d, 0.0) << "foot " << leg << " not in contact";
    const int pair = leg < 2 ? 0 : 1;  // FR, FL front; RR, RL rear
    measured[pair] += last.foot_force_z_N[leg];
    law[pair] += c.contact.stiffness_N_per_m1p5 * std::pow(d, 1.5);
    fz += last.foot_force_z_N[leg];
  }
  for (int pair = 0; pair < 2; ++pair) {
    EXPECT_NEAR(measured[pair], law[pair], 0.01 * law[pair]) << (pair ? "rear" : "front");
  }
  EXPECT_NEAR(fz, sim.totalMass() * c.gravity_mps2, 0.005 * sim.totalMass() * c.gravity_mps2);
}

/// Largest horizontal displacement (m) of any foot between t_from_s and t_to_s of passive
/// standing (default PD: hips held, springs carry the legs), from one 10 s run.
struct FootCreep {
  double from1_m = 0.0;  ///< t = 1 s -> 10 s
  double from5_m = 0.0;  ///< t = 5 s -> 10 s
};
FootCreep standingFootCreep(const SimConfig& c) {
  Simulator sim(c);
  EpisodeRequest r;
  r.initial = {0.0, 0.321, 0.0, 0.0, 0.0, 0.0};
  r.duration_s = 10.0;
  r.kp = c.kp_default;
  r.kd = c.kd_default;
  const EpisodeResult res = sim.run(r);
  EXPECT_EQ(res.status, Status::kOk) << res.reason;
  auto feetAt = [&](double t) {
    for (const auto& s : res.trajectory)
      if (s.t_s >= t) return sim.footPositions(s.sagittal, s.q);
    return sim.footPositions(res.trajectory.back().sagittal, res.trajectory.back().q);
  };
  const auto f1 = feetAt(1.0), f5 = feetAt(5.0), f10 = feetAt(10.0);
  FootCreep out;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    out.from1_m =
        std::max(out.from1_m, std::hypot(f10[leg][0] - f1[leg][0], f10[leg][1] - f1[leg][1]));
    out.from5_m =
        std::max(out.from5_m, std::hypot(f10[leg][0] - f5[leg][0], f10[leg][1] - f5[leg][1]));
  }
  return out;
}

TEST(SimStatics, StandingFeetSettleWithoutCreeping) {
  // The regularised friction (F_t = mu fn v / v_s below v_s) lets a loaded foot slide at
  // v ~ v_s F_t / (mu fn) until the horizontal spring load is gone: the standing robot must
  // settle into a footprint within a few seconds and then hold it. Measured (m, 1->10 s /
  // 5->10 s): v_s 0.01 1.45e-2 / still sliding; 0.05 (default) 1.33e-2 / ~1e-3; 0.1 8.4e-3.
  const FootCreep creep = standingFootCreep(defaultConfig());
  std::printf("foot creep: 1->10 s %.3e m, 5->10 s %.3e m\n", creep.from1_m, creep.from5_m);
  EXPECT_LT(creep.from1_m, 0.02) << "feet slid more than 2 cm while standing";
  EXPECT_LT(creep.from5_m, 2.5e-3) << "feet still sliding after 5 s of standing";
}

}  // namespace
}  // namespace pronk::sim
