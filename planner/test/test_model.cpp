// Physics tests of the sagittal SRBD model: each can catch a sign error.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <cmath>
#include <random>

#include "pronk/common/robot_layout.hpp"
#include "pronk/planner/model.hpp"

namespace pronk::planner {
namespace {

ModelParams elastic() { return ModelParams{}; }

// A stance configuration: CoM above the virtual foot, slightly compressed.
Vec6<double> stanceState(double x, double z, double pitch, double xd, double zd, double pr) {
  Vec6<double> s;
  s << x, z, pitch, xd, zd, pr;
  return s;
}

TEST(PlannerModel, RestPostureFootBelowHip) {
  const ModelParams p = elastic();
  double ex, ez;
  legForwardKinematics(p, 0.0, kRestThighRad, kRestCalfRad, ex, ez);
  EXPECT_NEAR(ex, 0.0, 1e-12);
  EXPECT_NEAR(ez, -p.l_virt_m, 5e-4);  // 0.213*sqrt(2) = 0.30123
  // Knee behind the hip: knee x = -l_thigh sin(q1) < 0.
  EXPECT_LT(-p.l_thigh_m * std::sin(kRestThighRad), 0.0);
  // IK of the rest posture returns the spring rest angles.
  double q1, q2;
  legInverseKinematics<double>(p, 0.0, -ez, 0.0, 0.0 + p.l_trunk_m, +1.0, q1, q2);
  EXPECT_NEAR(q1, kRestThighRad, 1e-9);
  EXPECT_NEAR(q2, kRestCalfRad, 1e-9);
}

TEST(PlannerModel, InverseThenForwardKinematicsRoundTrip) {
  const ModelParams p = elastic();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double x = 0.3 * U(rng), z = 0.27 + 0.05 * U(rng), pitch = 0.3 * U(rng);
    const double foot = x + 0.1 * U(rng) + (trial % 2 ? 1.0 : -1.0) * p.l_trunk_m;
    const double sign = trial % 2 ? 1.0 : -1.0;
    double q1, q2;
    legInverseKinematics<double>(p, x, z, pitch, foot, sign, q1, q2);
    ASSERT_LT(q2, 0.0) << "knee must point backward";
    double hx, hz, ex, ez;
    hipPosition(p, x, z, pitch, sign, hx, hz);
    legForwardKinematics(p, pitch, q1, q2, ex, ez);
    EXPECT_NEAR(hx + ex, foot, 1e-12);
    EXPECT_NEAR(hz + ez, 0.0, 1e-12);
  }
}

TEST(PlannerModel, PitchConventionNoseDownPositive) {
  const ModelParams p = elastic();
  double hx, hz;
  hipPosition(p, 0.0, 0.3, 0.1, +1.0, hx, hz);  // front hip, nose down
  EXPECT_LT(hz, 0.3);
  hipPosition(p, 0.0, 0.3, 0.1, -1.0, hx, hz);  // hind hip goes up
  EXPECT_GT(hz, 0.3);
}

TEST(PlannerModel, StanceJacobianMatchesFiniteDifferences) {
  const ModelParams p = elastic();
  const Vec3<double> q(0.02, 0.27, -0.05);
  const double virt = 0.04;
  Vec4<double> th;
  Eigen::Matrix<double, 4, 3> J;
  stanceKinematics<double>(p, q, virt, th, &J);
  const double eps = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Vec3<double> qp = q, qm = q;
    qp(k) += eps;
    qm(k) -= eps;
    Vec4<double> tp, tm;
    stanceKinematics<double>(p, qp, virt, tp, nullptr);
    stanceKinematics<double>(p, qm, virt, tm, nullptr);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(J(i, k), (tp(i) - tm(i)) / (2 * eps), 1e-7);
  }
}

TEST(PlannerModel, FlightConservesEnergy) {
  const ModelParams p = elastic();
  Vec6<double> s = stanceState(0.0, 0.4, 0.0, 1.0, 0.5, 0.3);
  const double e0 = trunkEnergy(p, s);
  for (int n = 0; n < 100; ++n) s = flightStep<double>(p, s, 0.003);
  EXPECT_NEAR(trunkEnergy(p, s), e0, 1e-10 * e0);
  EXPECT_NEAR(s(4), 0.5 - p.g_mps2 * 0.3, 1e-12);  // zd decreases: gravity points down
}

TEST(PlannerModel, UnactuatedStanceConservesTotalEnergy) {
  const ModelParams p = elastic();
  Vec6<double> s = stanceState(-0.03, 0.29, 0.02, 0.5, -0.3, 0.2);
  const double virt = 0.0;
  const Vec4<double> zero = Vec4<double>::Zero();
  const double e0 = stanceEnergy<double>(p, s, virt);
  double max_dev = 0.0;
  for (int n = 0; n < 40; ++n) {
    s = stanceStep<double>(p, s, zero, 0.001, virt);
    max_dev = std::max(max_dev, std::abs(stanceEnergy<double>(p, s, virt) - e0));
  }
  EXPECT_LT(max_dev, 1e-6 * e0);
  // Springs actually did something (state moved, energy exchanged).
  EXPECT_GT(std::abs(s(4) + 0.3), 0.01);
}

TEST(PlannerModel, EnergyRateEqualsMotorPowerInActuatedStance) {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 6, 1>>;
  const ModelParams p = elastic();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec6<double> s =
        stanceState(0.03 * U(rng), 0.28 + 0.01 * U(rng), 0.1 * U(rng), U(rng), U(rng), U(rng));
    Vec4<double> tau;
    tau << 20 * U(rng), 30 * U(rng), 20 * U(rng), 30 * U(rng);
    const double virt = 0.01 * U(rng);
    Vec6<AD> sa;
    for (int i = 0; i < 6; ++i) sa(i) = AD(s(i), 6, i);
    const AD e = stanceEnergy<AD>(p, sa, AD(virt));
    const Vec6<double> f = stanceDynamics<double>(p, s, tau, virt);
    const double dEdt = e.derivatives().dot(f);
    const Vec4<double> thd = stanceJointVelocities<double>(p, s, virt);
    const double power = tau.dot(thd);
    EXPECT_NEAR(dEdt, power, 1e-9 * (1.0 + std::abs(power)));
  }
}

TEST(PlannerModel, StiffStanceWithZeroTorqueFallsFreely) {
  ModelParams p = elastic();
  p.k_Nm_per_rad = {0, 0, 0, 0};
  const Vec6<double> s = stanceState(0.0, 0.28, 0.0, 0.0, 0.0, 0.0);
  const Vec6<double> f = stanceDynamics<double>(p, s, Vec4<double>::Zero(), 0.0);
  EXPECT_NEAR(f(4), -p.g_mps2, 1e-12);
}

TEST(PlannerModel, ThighTorquePushesTrunkForwardWhenFootBehind) {
  // A positive thigh torque swings the foot backward; with the foot fixed on
  // the ground, the trunk is pushed forward (+x).
  ModelParams p = elastic();
  p.k_Nm_per_rad = {0, 0, 0, 0};
  const Vec6<double> s = stanceState(0.0, 0.28, 0.0, 0.0, 0.0, 0.0);
  Vec4<double> tau;
  tau << 10.0, 0.0, 10.0, 0.0;
  const Vec6<double> f = stanceDynamics<double>(p, s, tau, 0.0);
  EXPECT_GT(f(3), 0.0);
}

}  // namespace
}  // namespace pronk::planner
