// Internal check of the plant's own recursive dynamics (TreeDynamics, used by the
// fixed-step integrator) against Simbody, the model of record: for random states with
// feet in contact, motors, springs and stops active, the state derivative (qdot, udot),
// the mass matrix and the power quadratures agree with Simbody's realize(Acceleration); the
// evaluation in use agrees with the previous implementation (evaluateReference) on every
// output the integrator reads, partials included.
// Compiled like the library sources (-UNDEBUG, Simbody includes; sim/CMakeLists.txt).
#include <gtest/gtest.h>

#include <random>

#include "model.hpp"
#include "test_util.hpp"
#include "tree_dynamics.hpp"

using namespace pronk;
using namespace pronk::sim;
using namespace pronk::sim::testing;

namespace {
void expectTreeMatchesSimbody(const SimConfig& cfg, unsigned seed) {
  detail::Model model(cfg);
  detail::TreeDynamics tree(model);
  EXPECT_NEAR(tree.totalMass(), model.totalMass(), 1e-12);
  SimTK::State& s = model.state();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  detail::Controls& c = model.controls();
  int in_contact = 0;
  for (int trial = 0; trial < 30; ++trial) {
    for (int i = 0; i < kNumJoints; ++i) {
      c.kp[i] = 30.0 * (1.0 + U(rng));
      c.kd[i] = 1.0 + U(rng);
      c.tau_const[i] = 5.0 * U(rng);
    }
    model.system().realize(s, SimTK::Stage::Instance);
    SimTK::Vector& Q = s.updQ();
    SimTK::Quaternion qt(SimTK::Rotation(SimTK::BodyRotationSequence, 0.3 * U(rng), SimTK::XAxis,
                                         0.4 * U(rng), SimTK::YAxis, 3.0 * U(rng), SimTK::ZAxis)
                             .convertRotationToQuaternion());
    for (int i = 0; i < 4; ++i) Q[i] = qt[i];
    Q[4] = U(rng);
    Q[5] = U(rng);
    Q[6] = 0.30 + 0.03 * U(rng);  // low enough for some feet to penetrate
    const JointArray rest = restPosture();
    for (int i = 0; i < kNumJoints; ++i) Q[7 + i] = rest[i] + 0.8 * U(rng);  // stops too
    SimTK::Vector& Uv = s.updU();
    for (int i = 0; i < 18; ++i) Uv[i] = (i < 6 ? 1.0 : 5.0) * U(rng);
    s.updTime() = 0.1 * trial;
    model.system().realize(s, SimTK::Stage::Acceleration);
    const SimTK::Vector& yd = s.getYDot();
    const detail::ForceReport rep = model.report();
    std::array<double, detail::kTreeNy + 3> y{};
    for (int i = 0; i < detail::kTreeNy; ++i) y[i] = s.getY()[i];
    detail::TreeEval e;
    tree.evaluate(s.getTime(), y.data(), e, true);
    for (int i = 0; i < detail::kTreeNy; ++i)
      EXPECT_NEAR(e.ydot[i], yd[i], 1e-10 * (1.0 + std::abs(yd[i])))
          << "trial " << trial << " y" << i;
    EXPECT_NEAR(e.ydot[detail::kTreeNy], rep.p_motor_abs_W,
                1e-10 * (1 + std::abs(rep.p_motor_abs_W)));
    EXPECT_NEAR(e.ydot[detail::kTreeNy + 1], rep.p_motor_W, 1e-10 * (1 + std::abs(rep.p_motor_W)));
    EXPECT_NEAR(e.ydot[detail::kTreeNy + 2], rep.p_passive_W,
                1e-10 * (1 + std::abs(rep.p_passive_W)));
    for (int leg = 0; leg < kNumLegs; ++leg) {
      EXPECT_NEAR(e.rep.gap_m[leg], rep.gap_m[leg], 1e-12);
      EXPECT_NEAR(e.rep.force_z_N[leg], rep.force_z_N[leg],
                  1e-9 * (1 + std::abs(rep.force_z_N[leg])));
      in_contact += rep.gap_m[leg] < 0.0 ? 1 : 0;
    }
    SimTK::Matrix M;
    model.matter().calcM(s, M);
    for (int i = 0; i < 18; ++i)
      for (int j = 0; j < 18; ++j) EXPECT_NEAR(e.M(i, j), M(i, j), 1e-12) << i << "," << j;
  }
  EXPECT_GT(in_contact, 10) << "the sample must exercise the contact forces";
}
}  // namespace

TEST(SimTreeDynamics, MatchesSimbodyAccelerations) { expectTreeMatchesSimbody(defaultConfig(), 7); }

TEST(SimTreeDynamics, MatchesSimbodyOnRoughTerrainWithFriction) {
  SimConfig cfg = defaultConfig();
  cfg.terrain.type = TerrainConfig::Type::kRough;
  cfg.joints.friction_Nm = 0.3;
  expectTreeMatchesSimbody(cfg, 11);
}

namespace {
// evaluate (compact spatial inertias, symmetric arrow LDL^T) against the previous
// implementation (6 x 6 spatial inertias, arrow LU) on random states: same state derivative,
// M, Q - C, D and K, forces and kinematic outputs (to rounding).
// Both kinematics paths: pins about a coordinate axis (ego.urdf) and the general formula.
void expectFastEvaluationMatchesReference(bool coordinate_axis_pins) {
  SimConfig cfg = defaultConfig();
  cfg.terrain.type = TerrainConfig::Type::kRough;
  cfg.joints.friction_Nm = 0.3;
  detail::Model model(cfg);
  detail::TreeDynamics tree(model, coordinate_axis_pins);
  EXPECT_EQ(tree.coordinateAxisPins(), coordinate_axis_pins ? kNumJoints : 0);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  detail::Controls& c = model.controls();
  const JointArray rest = restPosture();
  int in_contact = 0;
  auto near = [](double a, double b, double tol) {
    return std::abs(a - b) <= tol * (1.0 + std::abs(b));
  };
  for (int trial = 0; trial < 200; ++trial) {
    for (int i = 0; i < kNumJoints; ++i) {
      c.kp[i] = 30.0 * (1.0 + U(rng));
      c.kd[i] = 1.0 + U(rng);
      c.tau_const[i] = 5.0 * U(rng);
    }
    std::array<double, detail::kTreeNy + 3> y{};
    SimTK::Quaternion qt(SimTK::Rotation(SimTK::BodyRotationSequence, 0.5 * U(rng), SimTK::XAxis,
                                         0.5 * U(rng), SimTK::YAxis, 3.0 * U(rng), SimTK::ZAxis)
                             .convertRotationToQuaternion());
    const double scale = 1.0 + 0.01 * U(rng);  // unnormalised quaternion as between steps
    for (int i = 0; i < 4; ++i) y[i] = scale * qt[i];
    y[4] = U(rng);
    y[5] = U(rng);
    y[6] = 0.30 + 0.03 * U(rng);
    for (int i = 0; i < kNumJoints; ++i) y[7 + i] = rest[i] + 0.8 * U(rng);
    for (int i = 0; i < 18; ++i) y[detail::kTreeNq + i] = (i < 6 ? 1.0 : 5.0) * U(rng);
    const bool partials = trial % 4 != 3;
    detail::TreeEval a, b;
    tree.evaluate(0.01 * trial, y.data(), a, partials);
    tree.evaluateReference(0.01 * trial, y.data(), b, partials);
    for (int i = 0; i < detail::kTreeNy + 3; ++i)
      ASSERT_TRUE(near(a.ydot[i], b.ydot[i], 1e-10))
          << "trial " << trial << " ydot" << i << ": " << a.ydot[i] << " vs " << b.ydot[i];
    for (int i = 0; i < 18; ++i) {
      ASSERT_TRUE(near(a.QmC[i], b.QmC[i], 1e-10)) << "trial " << trial << " QmC" << i;
      for (int j = 0; j < 18 && partials; ++j) {
        ASSERT_TRUE(near(a.M(i, j), b.M(i, j), 1e-12)) << "M " << i << "," << j;
        ASSERT_TRUE(near(a.D(i, j), b.D(i, j), 1e-10)) << "D " << i << "," << j;
        ASSERT_TRUE(near(a.K(i, j), b.K(i, j), 1e-10)) << "K " << i << "," << j;
      }
    }
    for (int leg = 0; leg < kNumLegs; ++leg) {
      EXPECT_EQ(a.rep.gap_m[leg] < 0.0, b.rep.gap_m[leg] < 0.0);
      EXPECT_NEAR(a.rep.gap_m[leg], b.rep.gap_m[leg], 1e-13);
      EXPECT_TRUE(near(a.rep.force_z_N[leg], b.rep.force_z_N[leg], 1e-10));
      in_contact += a.rep.gap_m[leg] < 0.0 ? 1 : 0;
    }
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(near(a.com[i], b.com[i], 1e-13));
      EXPECT_TRUE(near(a.com_v[i], b.com_v[i], 1e-12));
      EXPECT_TRUE(near(a.trunk_v[i], b.trunk_v[i], 1e-13));
      for (int j = 0; j < 3; ++j) EXPECT_TRUE(near(a.trunk_R(i, j), b.trunk_R(i, j), 1e-14));
    }
  }
  EXPECT_GT(in_contact, 100) << "the sample must exercise the contact forces";
}
}  // namespace

TEST(SimTreeDynamics, FastEvaluationMatchesReference) {
  expectFastEvaluationMatchesReference(true);
}

TEST(SimTreeDynamics, FastEvaluationMatchesReferenceWithGeneralPins) {
  expectFastEvaluationMatchesReference(false);
}
