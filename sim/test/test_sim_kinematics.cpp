// Internal check of the closed-form foot kinematics used by the CVODE root
// functions (Model::footGaps) against Simbody's own position realization.
// Compiled like the library sources (-UNDEBUG, Simbody includes; sim/CMakeLists.txt).
#include <gtest/gtest.h>

#include <random>

#include "model.hpp"
#include "test_util.hpp"

using namespace pronk;
using namespace pronk::sim;
using namespace pronk::sim::testing;

namespace {
void expectGapsMatch(const SimConfig& cfg, unsigned seed) {
  detail::Model model(cfg);
  ASSERT_TRUE(model.closedFormFootKinematics()) << "the Go1 legs are plain chains";
  SimTK::State& s = model.state();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    model.system().realize(s, SimTK::Stage::Instance);
    SimTK::Vector& Q = s.updQ();
    // Non-unit quaternion on purpose: both paths must normalise it.
    const double scale = 1.0 + 0.05 * U(rng);
    SimTK::Quaternion qt(SimTK::Rotation(SimTK::BodyRotationSequence, 0.5 * U(rng), SimTK::XAxis,
                                         0.8 * U(rng), SimTK::YAxis, 3.0 * U(rng), SimTK::ZAxis)
                             .convertRotationToQuaternion());
    for (int i = 0; i < 4; ++i) Q[i] = scale * qt[i];
    Q[4] = 0.5 + U(rng);
    Q[5] = 0.3 * U(rng);
    Q[6] = 0.3 + 0.1 * U(rng);
    for (int j = 0; j < kNumJoints; ++j) Q[model.qIndex(j)] = 1.5 * U(rng);
    std::vector<double> q(&Q[0], &Q[0] + s.getNQ());
    model.system().realize(s, SimTK::Stage::Position);
    std::array<double, kNumLegs> closed{};
    model.footGaps(q.data(), closed);
    for (int leg = 0; leg < kNumLegs; ++leg)
      EXPECT_NEAR(closed[leg], model.footGap(s, leg), 1e-12) << "trial " << trial << " leg " << leg;
  }
}
}  // namespace

TEST(SimModel, ClosedFormFootGapMatchesSimbody) { expectGapsMatch(defaultConfig(), 1); }

TEST(SimModel, ClosedFormFootGapMatchesSimbodyOnRoughTerrain) {
  expectGapsMatch(loadSimConfig(PRONK_SIM_SOURCE_DIR "/config/rough.yaml"), 2);
}
