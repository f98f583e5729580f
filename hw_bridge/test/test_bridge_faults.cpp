// Bridge behaviours that need their own inputs: faults from one cause alone, transport errors,
// and replies decoded with a calibration whose reply scale differs from the command scale.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "pronk/hw_bridge/bridge.hpp"
#include "pronk/hw_bridge/calibration.hpp"
#include "pronk/hw_bridge/emulator.hpp"
#include "pronk/hw_bridge/virtual_bus.hpp"

using namespace pronk;
using namespace pronk::hw_bridge;

namespace {

double rest(int j) {
  const int k = j % kJointsPerLeg;
  return k == kThigh ? kRestThighRad : k == kCalf ? kRestCalfRad : 0.0;
}

// A real virtual-bus endpoint whose receive() fails (-1, as a closed socket does) once armed.
class FailingTransport : public CanTransport {
 public:
  explicit FailingTransport(VirtualCanEndpoint* inner) : inner_(inner) {}
  int numBuses() const override { return inner_->numBuses(); }
  TxStatus send(int bus, const CanFrame& frame) override { return inner_->send(bus, frame); }
  int receive(RxFrame* out, int max_frames, int64_t timeout_ns) override {
    if (fail_) return -1;
    return inner_->receive(out, max_frames, timeout_ns);
  }
  const BusCounters& counters(int bus) const override { return inner_->counters(bus); }
  void fail() { fail_ = true; }

 private:
  VirtualCanEndpoint* inner_;
  bool fail_ = false;
};

struct Rig {
  BridgeConfig cfg;
  VirtualCanNetwork net{netOptions()};
  std::unique_ptr<FailingTransport> transport;
  std::unique_ptr<ActuatorEmulator> emu;
  std::unique_ptr<Bridge> bridge;
  int64_t t = 0;

  static VirtualCanNetwork::Options netOptions() {
    VirtualCanNetwork::Options o;
    o.num_buses = 4;
    return o;
  }
  explicit Rig(BridgeConfig c) : cfg(std::move(c)) {
    transport = std::make_unique<FailingTransport>(net.createEndpoint());
    emu = std::make_unique<ActuatorEmulator>(net.createEndpoint(), emulatedMotors(cfg));
    bridge = std::make_unique<Bridge>(cfg, transport.get());
  }
  TickStatus tick() {
    t += cfg.periodNs();
    net.setTime(t);
    emu->step(t);
    return bridge->tick(t);
  }
  void run(int n) {
    JointCommand c;
    for (int j = 0; j < kNumJoints; ++j) {
      c.q_rad[j] = rest(j);
      c.kp_Nm_per_rad[j] = 20.0;
      c.kd_Nms_per_rad[j] = 0.5;
    }
    for (int i = 0; i < n; ++i) {
      ASSERT_TRUE(bridge->setJointCommand(c, t + cfg.periodNs()));
      ASSERT_NE(tick(), TickStatus::kTransportError);
    }
  }
  void enable() {
    bridge->requestEnable();
    for (int i = 0; i < 5; ++i) tick();
    ASSERT_EQ(bridge->mode(), BridgeMode::kDamping);
  }
};

BridgeConfig quickConfig() {
  BridgeConfig c = defaultBridgeConfig(4);
  c.ramp_s = 0.0;
  c.spring.enabled = false;
  return c;
}

}  // namespace

TEST(BridgeFaults, OverTemperatureFromTemperatureAlone) {
  Rig r(quickConfig());
  r.enable();
  r.run(20);
  // Just below the limit (80 C) with no error code: no fault.
  r.emu->faults(4).temperature_C = 79.0;
  r.run(20);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kRunning);
  EXPECT_EQ(r.bridge->diagnostics().faults, 0u);
  // Above the limit, error code still 0: over-temperature, and only that.
  r.emu->faults(4).temperature_C = 81.0;
  r.run(3);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kFault);
  EXPECT_EQ(r.bridge->diagnostics().faults, uint32_t(kFaultOverTemperature));
  EXPECT_EQ(r.bridge->diagnostics().fault_joints, 1u << 4);
  EXPECT_EQ(r.bridge->diagnostics().joints[4].error_code, 0);
  EXPECT_DOUBLE_EQ(r.bridge->diagnostics().joints[4].temperature_C, 81.0);
}

TEST(BridgeFaults, TransportErrorLatchesAndTickReportsIt) {
  Rig r(quickConfig());
  r.enable();
  r.run(20);
  EXPECT_EQ(r.tick(), TickStatus::kOk);
  r.transport->fail();
  EXPECT_EQ(r.tick(), TickStatus::kTransportError);
  EXPECT_TRUE(r.bridge->diagnostics().faults & kFaultTransport);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kFault);
  // Latched: still reported while the transport keeps failing, commands are damping only.
  EXPECT_EQ(r.tick(), TickStatus::kTransportError);
  EXPECT_DOUBLE_EQ(r.bridge->lastMotorCommand(0).kp_Nm_per_rad, 0.0);
}

TEST(BridgeFaults, RepliesUseTheCalibrationsReplyTorqueScale) {
  // Calibration file with a model whose reply current spans +-40 Nm, commands +-18 Nm.
  YAML::Node n = YAML::LoadFile(std::string(PRONK_HW_CONFIG_DIR) + "/go1_4bus.yaml");
  YAML::Node m;
  m["p_max_rad"] = 12.5;
  m["v_max_rad_s"] = 50.0;
  m["t_max_Nm"] = 18.0;
  m["reply_t_max_Nm"] = 40.0;
  m["kp_max_Nm_per_rad"] = 500;
  m["kd_max_Nms_per_rad"] = 5;
  n["actuator_models"]["Wide-reply"] = m;
  n["joints"]["FR_hip"]["model"] = "Wide-reply";
  n["joints"]["FR_hip"]["tau_max_Nm"] = 18.0;
  const HardwareSetup setup = hardwareSetupFromYaml(n);
  VirtualCanNetwork::Options o;
  o.num_buses = 4;
  VirtualCanNetwork net(o);
  VirtualCanEndpoint* ep = net.createEndpoint();
  VirtualCanEndpoint* motor = net.createEndpoint();
  Bridge bridge(setup.bridge, ep);
  // Reply of FR_hip (bus 0, id 1) written by hand: p 0x8000, v 0x800, i 0xBFF = 3071, 30 C.
  CanFrame f;
  f.id = can::kMasterId;
  f.dlc = 8;
  const uint8_t d[8] = {0x01, 0x80, 0x00, 0x80, 0x0B, 0xFF, 0x1E, 0x00};
  for (int i = 0; i < 8; ++i) f.data[i] = d[i];
  ASSERT_EQ(motor->send(0, f), TxStatus::kOk);
  net.setTime(1000000);
  bridge.tick(1000000);
  ASSERT_TRUE(bridge.states().valid[0]);
  // 3071 * 80 / 4095 - 40 = 19.995 Nm (the command scale would give 8.998 Nm).
  EXPECT_NEAR(bridge.states().tau_Nm[0], 3071.0 * 80.0 / 4095.0 - 40.0, 1e-9);
  EXPECT_DOUBLE_EQ(bridge.states().temperature_C[0], 30.0);
  // A disabled bridge polls with zero-torque commands on the command scale: t 0 -> code 0x800.
  net.setTime(2000000);
  RxFrame rx[64];
  const int k = motor->receive(rx, 64, 0);
  bool seen = false;
  for (int i = 0; i < k; ++i) {
    if (rx[i].bus != 0 || rx[i].frame.id != 1) continue;
    seen = true;
    EXPECT_EQ(rx[i].frame.data[6] & 0x0F, 0x8);
    EXPECT_EQ(rx[i].frame.data[7], 0x00);
  }
  EXPECT_TRUE(seen);
}

// The total predicted torque kp (q - q_m) + kd (qd - qd_m) + tau_ff is clamped, not only its
// parts: a saturated position term plus a feedforward must not add up beyond tau_max.
TEST(BridgeFaults, PredictedTorqueClampIncludesFeedforward) {
  Rig r(quickConfig());
  r.enable();
  r.run(20);
  JointCommand c;
  for (int j = 0; j < kNumJoints; ++j) {
    c.q_rad[j] = rest(j);
    c.kp_Nm_per_rad[j] = 20.0;
    c.kd_Nms_per_rad[j] = 0.5;
  }
  const int j = 1;  // FR_thigh, tau_max 23.7 Nm, direction +1, gear 1 (default config)
  c.kp_Nm_per_rad[j] = 200.0;
  c.q_rad[j] = rest(j) + 0.5;  // 100 Nm demanded by the PD term alone
  c.tau_Nm[j] = 20.0;          // plus 20 Nm feedforward
  ASSERT_TRUE(r.bridge->setJointCommand(c, r.t + r.cfg.periodNs()));
  r.tick();
  const can::MitCommand& mc = r.bridge->lastMotorCommand(j);
  const double q = r.bridge->states().q_rad[j], qd = r.bridge->states().qd_rad_s[j];
  const double pred =
      mc.kp_Nm_per_rad * (mc.p_rad - q) + mc.kd_Nms_per_rad * (mc.v_rad_s - qd) + mc.t_ff_Nm;
  EXPECT_LE(std::abs(pred), 23.7 + 1e-9) << "pred " << pred;
  EXPECT_GT(pred, 23.7 - 1e-6);  // saturated, in the commanded direction
  EXPECT_LT(mc.t_ff_Nm, 20.0);   // the feedforward gave way
}
