// Hardware-in-the-loop: bridge -> virtual CAN -> emulated drives -> pronk::sim plant.
#include <gtest/gtest.h>

#include <cmath>

#include "pronk/hw_bridge/bridge.hpp"
#include "pronk/hw_bridge/sim_plant.hpp"
#include "pronk/hw_bridge/virtual_bus.hpp"

using namespace pronk;
using namespace pronk::hw_bridge;

namespace {
double rest(int j) {
  const int k = j % kJointsPerLeg;
  return k == kThigh ? kRestThighRad : k == kCalf ? kRestCalfRad : 0.0;
}
}  // namespace

TEST(HwBridgeSim, BridgeStandsTheSimulatedRobotThroughCan) {
  sim::SimConfig sc;  // thesis springs (50 Nm/rad), flat ground
  sim::Simulator plant(sc);
  plant.reset({0.0, 0.33, 0.0, 0.0, 0.0, 0.0});
  BridgeConfig cfg = defaultBridgeConfig(4);
  cfg.ramp_s = 0.2;
  cfg.joints[4].direction = -1.0;  // a mirrored, offset, geared joint: calibration must round-trip
  cfg.joints[4].zero_offset_rad = 0.4;
  cfg.joints[4].gear_ratio = 1.5;
  VirtualCanNetwork::Options o;
  o.num_buses = 4;
  VirtualCanNetwork net(o);
  Bridge bridge(cfg, net.createEndpoint());
  ActuatorEmulator drives(net.createEndpoint(), plantMotors(cfg));
  SimPlantLink link(&drives, cfg, &plant);

  const int64_t period = cfg.periodNs();
  int64_t t = 0;
  bool plant_ok = true;
  JointCommand cmd;
  for (int j = 0; j < kNumJoints; ++j) {
    cmd.q_rad[j] = rest(j);
    cmd.kp_Nm_per_rad[j] = j % kJointsPerLeg == kHip ? 20.0 : 0.0;  // hips by PD, rest by Eq. 30
    cmd.kd_Nms_per_rad[j] = 0.3;
  }
  auto tick = [&](int n, bool command) {
    for (int i = 0; i < n; ++i) {
      t += period;
      net.setTime(t);
      drives.step(t);
      plant_ok = plant_ok && link.advance(double(period) * 1e-9);
      if (command) bridge.setJointCommand(cmd, t);
      bridge.tick(t);
    }
  };
  bridge.requestEnable();
  tick(5, false);
  ASSERT_EQ(bridge.mode(), BridgeMode::kDamping);
  tick(1500, true);
  ASSERT_TRUE(plant_ok);
  EXPECT_EQ(bridge.mode(), BridgeMode::kRunning);
  EXPECT_EQ(bridge.diagnostics().faults, 0u);
  sim::JointStateOut s = plant.currentState();
  EXPECT_GT(s.sagittal[1], 0.2);  // standing: trunk height
  EXPECT_LT(s.sagittal[1], 0.34);
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_TRUE(s.contact[leg]) << leg;
  // Bridge joint states = plant joint states (quantisation + one tick of motion).
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_NEAR(bridge.states().q_rad[j], s.q[j], 3e-3) << j;
  }
  // The plant receives the Eq. 30 law (kp 60 on thigh/calf, merged with the command).
  EXPECT_NEAR(link.lastPlantCommand().kp[1], 60.0, 0.2);
  EXPECT_NEAR(link.lastPlantCommand().q_ref[1], rest(1), 1e-3);
  EXPECT_NEAR(link.lastPlantCommand().kp[4], 60.0, 0.3);  // through the geared, mirrored joint
  EXPECT_NEAR(link.lastPlantCommand().q_ref[4], rest(4), 2e-3);
  // Sign check: asking FR_thigh to swing further back moves it that way in the plant.
  const double q_before = s.q[1];
  cmd.q_rad[1] = rest(1) + 0.3;
  cmd.kp_Nm_per_rad[1] = 40.0;
  tick(500, true);
  ASSERT_TRUE(plant_ok);
  EXPECT_GT(plant.currentState().q[1], q_before + 0.03);
  // Watchdog -> damping on the plant too (kp 0 reaches the simulated joints).
  tick(100, false);
  EXPECT_EQ(bridge.mode(), BridgeMode::kDamping);
  EXPECT_DOUBLE_EQ(link.lastPlantCommand().kp[1], 0.0);
  EXPECT_GT(link.lastPlantCommand().kd[1], 0.5);
}
