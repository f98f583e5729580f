// Internal check of the plant's own recursive dynamics (TreeDynamics, used by the
// fixed-step integrator) against Simbody, the model of record: for random states with
// feet in contact, motors, springs and stops active, the state derivative (qdot, udot),
// the mass matrix and the power quadratures agree with Simbody's realize(Acceleration).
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
