// Whole-body centre-of-mass outputs (SimConfig::outputs.point = com): the CoM of
// a free-flying robot is exactly ballistic while the legs swing, the initial
// placement round-trips, and the trunk origin (the default point) is not ballistic.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.hpp"

namespace pronk::sim {
namespace {

using testing::defaultConfig;

constexpr double kG = 9.81;

SimConfig comConfig() {
  SimConfig c = defaultConfig();
  c.outputs.point = OutputConfig::Point::kCenterOfMass;
  return c;
}

// Airborne for 0.3 s with large alternating leg torques: the legs swing hard.
EpisodeRequest swingingFlight(const SagittalState& x0) {
  EpisodeRequest r;
  r.initial = x0;
  r.duration_s = 0.3;
  r.sample_rate_hz = 0.0;
  r.feedforward.nominal_dt_s = 0.03;
  for (int k = 0; k < 10; ++k) {
    const double sgn = k % 2 == 0 ? 1.0 : -1.0;
    r.feedforward.nominal_Nm.push_back({20.0 * sgn, -30.0 * sgn, -20.0 * sgn, 30.0 * sgn});
  }
  for (int k = 1; k <= 30; ++k) r.output_times_s.push_back(0.01 * k);
  return r;
}

TEST(SimCom, InitialPlacementRoundTrips) {
  Simulator sim(comConfig());
  const SagittalState x0{0.37, 0.41, -0.12, 1.3, 0.4, 0.9};
  EpisodeRequest r;
  r.initial = x0;
  r.duration_s = 1e-3;
  r.output_times_s = {0.0};
  r.sample_rate_hz = 0.0;
  const EpisodeResult res = sim.run(r);
  ASSERT_EQ(res.status, Status::kOk) << res.reason;
  ASSERT_EQ(res.outputs.size(), 1u);
  for (int i = 0; i < kNumSagittalStates; ++i) EXPECT_NEAR(res.outputs[0][i], x0[i], 1e-9) << i;
  // The legs hang below the hips: the trunk origin sits above the CoM (a few cm) and
  // moves with the CoM plus pitch_rate x offset.
  const auto& y = res.final_full_state;
  const double trunk_z = y[6];
  EXPECT_GT(trunk_z - x0[1], 0.01);
  EXPECT_LT(trunk_z - x0[1], 0.08);
  // Same request with the default point puts the trunk origin itself at x0.
  Simulator sim_t(defaultConfig());
  const EpisodeResult rt = sim_t.run(r);
  ASSERT_EQ(rt.status, Status::kOk);
  EXPECT_NEAR(rt.outputs[0][1], x0[1], 1e-9);
  const double t = res.t_end_s;
  EXPECT_NEAR(rt.final_full_state[6], x0[1] + x0[4] * t - 0.5 * kG * t * t, 2e-5);
}

TEST(SimCom, CentreOfMassIsBallisticWhileLegsSwing) {
  const SagittalState x0{0.0, 1.5, 0.05, 0.8, 1.2, 0.5};
  SimConfig cfg = comConfig();  // tight tolerances: "exactly" ballistic
  cfg.integrator.method = IntegratorConfig::Method::kCvodeBdf;
  cfg.integrator.rtol = 1e-8;
  cfg.integrator.atol_position_m = 1e-10;
  cfg.integrator.atol_quaternion = 1e-10;
  cfg.integrator.atol_velocity = 1e-9;
  Simulator sim(cfg);
  const EpisodeResult res = sim.run(swingingFlight(x0));
  ASSERT_EQ(res.status, Status::kOk) << res.reason;
  ASSERT_TRUE(res.touchdown_times_s.empty());
  ASSERT_EQ(res.outputs.size(), 30u);
  double max_err = 0.0, max_vel_err = 0.0;
  for (std::size_t k = 0; k < res.outputs.size(); ++k) {
    const double t = 0.01 * static_cast<double>(k + 1);
    const auto& o = res.outputs[k];
    max_err = std::max(max_err, std::abs(o[0] - (x0[0] + x0[3] * t)));
    max_err = std::max(max_err, std::abs(o[1] - (x0[1] + x0[4] * t - 0.5 * kG * t * t)));
    max_vel_err = std::max(max_vel_err, std::abs(o[3] - x0[3]));
    max_vel_err = std::max(max_vel_err, std::abs(o[4] - (x0[4] - kG * t)));
  }
  EXPECT_LT(max_err, 3e-7);
  EXPECT_LT(max_vel_err, 3e-6);

  // The fixed-step integrator with its own CoM kinematics (the torque jumps drive the
  // joints into their stops; measured error 4.2e-3 / 3.8e-4 m at 1 / 0.1 ms steps).
  SimConfig cf = comConfig();
  cf.integrator.fixed_step_s = 2e-5;
  cf.integrator.stance_step_s = 2e-5;
  Simulator sim_f(cf);
  const EpisodeResult rf = sim_f.run(swingingFlight(x0));
  ASSERT_EQ(rf.status, Status::kOk) << rf.reason;
  ASSERT_EQ(rf.outputs.size(), 30u);
  double f_err = 0.0, f_vel_err = 0.0;
  for (std::size_t k = 0; k < rf.outputs.size(); ++k) {
    const double t = 0.01 * static_cast<double>(k + 1);
    const auto& o = rf.outputs[k];
    f_err = std::max(f_err, std::abs(o[1] - (x0[1] + x0[4] * t - 0.5 * kG * t * t)));
    f_vel_err = std::max(f_vel_err, std::abs(o[4] - (x0[4] - kG * t)));
    f_vel_err = std::max(f_vel_err, std::abs(o[3] - x0[3]));
  }
  EXPECT_LT(f_err, 1e-4);
  EXPECT_LT(f_vel_err, 1e-3);

  // Control: the trunk origin of the same motion is far from ballistic (the legs
  // swing), so the test above can tell the two points apart.
  Simulator sim_t(defaultConfig());
  const EpisodeResult rt = sim_t.run(swingingFlight(x0));
  ASSERT_EQ(rt.status, Status::kOk) << rt.reason;
  double trunk_vel_dev = 0.0;
  for (std::size_t k = 0; k < rt.outputs.size(); ++k) {
    const double t = 0.01 * static_cast<double>(k + 1);
    // Its start velocity is the CoM velocity only approximately; compare the shape.
    trunk_vel_dev = std::max(trunk_vel_dev, std::abs(rt.outputs[k][4] - (x0[4] - kG * t)));
  }
  EXPECT_GT(trunk_vel_dev, 0.05);
}

TEST(SimCom, ConfigKeyIsStrict) {
  const std::string base = "joints: {}\ncontact: {}\nterrain: {type: flat}\nintegrator: {}\n";
  EXPECT_EQ(simConfigFromYaml(base + "outputs: {point: com}\n").outputs.point,
            OutputConfig::Point::kCenterOfMass);
  EXPECT_EQ(simConfigFromYaml(base).outputs.point, OutputConfig::Point::kTrunkOrigin);
  try {
    simConfigFromYaml(base + "outputs: {point: hips}\n");
    FAIL() << "bad outputs.point accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("outputs.point"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pronk::sim
