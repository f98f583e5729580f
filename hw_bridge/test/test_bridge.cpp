// Size (~600 lines): the Bridge unit tests (modes, limits, watchdog, feedforward, e-stop) on one
// virtual-bus fixture; a split would copy the fixture.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "pronk/hw_bridge/bridge.hpp"
#include "pronk/hw_bridge/emulator.hpp"
#include "pronk/hw_bridge/virtual_bus.hpp"

// Allocation counter for the no-allocation-in-the-loop test.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
static std::atomic<long> g_allocations{0};
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace pronk;
using namespace pronk::hw_bridge;

namespace {

double rest(int j) {
  const int k = j % kJointsPerLeg;
  return k == kThigh ? kRestThighRad : k == kCalf ? kRestCalfRad : 0.0;
}

struct Rig {
  BridgeConfig cfg;
  VirtualCanNetwork net;
  VirtualCanEndpoint* bridge_ep;
  VirtualCanEndpoint* sniffer;
  std::unique_ptr<ActuatorEmulator> emu;
  std::unique_ptr<Bridge> bridge;
  int64_t t = 0;

  static VirtualCanNetwork::Options netOptions(int buses, int qlen) {
    VirtualCanNetwork::Options o;
    o.num_buses = buses;
    o.tx_queue_len = qlen;
    return o;
  }
  explicit Rig(BridgeConfig c = defaultBridgeConfig(4), int buses = 4, int qlen = 64)
      : cfg(c), net(netOptions(buses, qlen)) {
    bridge_ep = net.createEndpoint();
    bridge_ep->setErrorMask(kErrBusOff | kErrRestarted);
    sniffer = net.createEndpoint();
    std::vector<EmulatedMotorParams> motors;
    for (int j = 0; j < kNumJoints; ++j) {
      const JointCalibration& jc = cfg.joints[j];
      EmulatedMotorParams p;
      p.motor_id = uint8_t(jc.motor_id);
      p.bus = jc.bus;
      for (const auto& m : cfg.models) {
        if (m.name == jc.model) p.model = m;
      }
      p.initial_p_rad = jc.zero_offset_rad + jc.direction * jc.gear_ratio * rest(j);
      motors.push_back(p);
    }
    emu = std::make_unique<ActuatorEmulator>(net.createEndpoint(), motors);
    bridge = std::make_unique<Bridge>(cfg, bridge_ep);
  }
  void tick(int n = 1) {
    for (int i = 0; i < n; ++i) {
      t += cfg.periodNs();
      net.setTime(t);
      emu->step(t);
      bridge->tick(t);
    }
  }
  void enable() {
    bridge->requestEnable();
    tick(5);
    ASSERT_EQ(bridge->mode(), BridgeMode::kDamping);
  }
  JointCommand hold(double kp = 20.0, double kd = 0.5) const {
    JointCommand c;
    for (int j = 0; j < kNumJoints; ++j) {
      c.q_rad[j] = rest(j);
      c.kp_Nm_per_rad[j] = kp;
      c.kd_Nms_per_rad[j] = kd;
    }
    return c;
  }
  // Commands `c` every tick for n ticks.
  void run(const JointCommand& c, int n) {
    for (int i = 0; i < n; ++i) {
      ASSERT_TRUE(bridge->setJointCommand(c, t + cfg.periodNs()));
      tick();
    }
  }
};

BridgeConfig quickConfig() {
  BridgeConfig c = defaultBridgeConfig(4);
  c.ramp_s = 0.0;
  c.spring.enabled = false;
  return c;
}

}  // namespace

TEST(Bridge, EnableSendsZeroCommandThenEnterMotorMode) {
  Rig r(quickConfig());
  r.bridge->requestEnable();
  r.tick();
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kEnabling);
  r.net.setTime(r.t + 10000000);
  RxFrame rx[64];
  const int n = r.sniffer->receive(rx, 64, 0);
  ASSERT_EQ(n, 2 * kNumJoints);
  int zero_first = 0;
  for (int bus = 0; bus < 4; ++bus) {
    for (int id = 1; id <= 3; ++id) {
      int seen = 0;
      for (int k = 0; k < n; ++k) {
        if (rx[k].bus != bus || rx[k].frame.id != uint32_t(id)) continue;
        can::Special s;
        const bool special = can::isSpecialFrame(rx[k].frame.data, 8, &s);
        if (seen == 0 && !special) {
          const auto c = can::unpackCommand(rx[k].frame.data, *can::findBuiltinModel("Go1-calf"));
          if (c.kp_Nm_per_rad == 0 && c.kd_Nms_per_rad == 0 && std::abs(c.t_ff_Nm) < 0.01)
            ++zero_first;
        }
        if (seen == 1) {
          EXPECT_TRUE(special && s == can::Special::kEnterMotorMode);
        }
        ++seen;
      }
      EXPECT_EQ(seen, 2);
    }
  }
  EXPECT_EQ(zero_first, kNumJoints);
  r.tick(2);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kDamping);
  for (int i = 0; i < kNumJoints; ++i) EXPECT_TRUE(r.emu->state(i).motor_mode);
  // Damping command: kp 0, kd = damping.
  r.tick();
  EXPECT_DOUBLE_EQ(r.bridge->lastMotorCommand(4).kp_Nm_per_rad, 0.0);
  EXPECT_NEAR(r.bridge->lastMotorCommand(4).kd_Nms_per_rad, 1.0, 1e-12);
}

TEST(Bridge, JointStatesInSiWithCalibration) {
  BridgeConfig c = quickConfig();
  c.joints[4].direction = -1.0;
  c.joints[4].zero_offset_rad = 0.3;
  c.joints[4].gear_ratio = 2.0;
  c.joints[5].gear_ratio = 1.5;
  Rig r(c);
  r.enable();
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_NEAR(r.bridge->states().q_rad[j], rest(j), 2e-3) << j;  // emulator starts at rest
  }
  // Command the calibrated joints away from rest: the joint (not motor) must reach the target.
  JointCommand cmd = r.hold(30.0, 1.0);
  cmd.q_rad[4] = rest(4) + 0.2;
  cmd.q_rad[5] = rest(5) - 0.15;
  r.run(cmd, 1500);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kRunning);
  EXPECT_NEAR(r.bridge->states().q_rad[4], rest(4) + 0.2, 3e-3);
  EXPECT_NEAR(r.bridge->states().q_rad[5], rest(5) - 0.15, 3e-3);
  // Motor side: p = zero + dir * gear * q.
  EXPECT_NEAR(r.emu->state(4).p_rad, 0.3 - 2.0 * (rest(4) + 0.2), 5e-3);
  // Joint-side gains map to kp / gear^2 at the motor.
  EXPECT_NEAR(r.bridge->lastMotorCommand(4).kp_Nm_per_rad, 30.0 / 4.0, 1e-9);
  EXPECT_NEAR(r.bridge->lastMotorCommand(5).kd_Nms_per_rad, 1.0 / 2.25, 1e-9);
}

TEST(Bridge, SpringCompensationEq30AroundRestPosture) {
  BridgeConfig c = quickConfig();
  c.spring.enabled = true;  // Kp 60, Kd 1
  Rig r(c);
  r.enable();
  // Pure spring compensation: zero-gain command, thigh pushed by an external torque.
  JointCommand cmd;
  for (int j = 0; j < kNumJoints; ++j) cmd.q_rad[j] = rest(j);
  r.emu->setExternalTorque(1, 3.0);  // FR_thigh
  r.run(cmd, 2000);
  const double q = r.bridge->states().q_rad[1];
  // Static balance 60 (q_rest - q) + 3 = 0.
  EXPECT_NEAR(q - rest(1), 3.0 / 60.0, 3e-3);
  const auto& mc = r.bridge->lastMotorCommand(1);
  EXPECT_NEAR(mc.kp_Nm_per_rad, 60.0, 1e-9);
  EXPECT_NEAR(mc.kd_Nms_per_rad, 1.0, 1e-9);
  EXPECT_NEAR(mc.p_rad, rest(1), 1e-9);
  // Hips are not spring-compensated by default.
  EXPECT_DOUBLE_EQ(r.bridge->lastMotorCommand(0).kp_Nm_per_rad, 0.0);
  // Combined with a joint PD: q_c = (kp q_cmd + 60 q_rest) / (kp + 60).
  cmd.q_rad[1] = rest(1) + 0.4;
  cmd.kp_Nm_per_rad[1] = 20.0;
  r.emu->setExternalTorque(1, 0.0);
  r.run(cmd, 2000);
  EXPECT_NEAR(r.bridge->states().q_rad[1], rest(1) + 20.0 * 0.4 / 80.0, 3e-3);
}

TEST(Bridge, WatchdogTripsToDampingAndRecovers) {
  Rig r(quickConfig());
  r.enable();
  JointCommand cmd = r.hold();
  r.run(cmd, 100);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kRunning);
  r.tick(49);  // watchdog 50 ms
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kRunning);
  r.tick(2);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kDamping);
  EXPECT_TRUE(r.bridge->diagnostics().watchdog_tripped);
  EXPECT_EQ(r.bridge->diagnostics().watchdog_trips, 1u);
  r.tick();
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_DOUBLE_EQ(r.bridge->lastMotorCommand(j).kp_Nm_per_rad, 0.0);
    EXPECT_NEAR(r.bridge->lastMotorCommand(j).kd_Nms_per_rad, 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(r.bridge->lastMotorCommand(j).t_ff_Nm, 0.0);
  }
  // Motors keep receiving frames: the firmware's 25 ms timeout never fires.
  r.tick(100);
  for (int i = 0; i < kNumJoints; ++i) EXPECT_FALSE(r.emu->state(i).timed_out);
  r.run(cmd, 5);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kRunning);
}

TEST(Bridge, RejectsNanAndOutOfRangeCommandsAndKeepsThePrevious) {
  Rig r(quickConfig());
  r.enable();
  JointCommand good = r.hold(25.0, 0.5);
  r.run(good, 10);
  JointCommand bad = good;
  bad.q_rad[3] = std::nan("");
  EXPECT_FALSE(r.bridge->setJointCommand(bad, r.t));
  bad = good;
  bad.kp_Nm_per_rad[7] = -1.0;
  EXPECT_FALSE(r.bridge->setJointCommand(bad, r.t));
  bad = good;
  bad.tau_Nm[2] = 100.0;
  EXPECT_FALSE(r.bridge->setJointCommand(bad, r.t));
  bad = good;
  bad.q_rad[2] = 5.0;  // calf far outside its limits
  EXPECT_FALSE(r.bridge->setJointCommand(bad, r.t));
  bad = good;
  bad.qd_rad_s[0] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(r.bridge->setJointCommand(bad, r.t));
  r.tick();
  EXPECT_EQ(r.bridge->diagnostics().commands_rejected, 5u);
  EXPECT_NEAR(r.bridge->lastMotorCommand(7).kp_Nm_per_rad, 25.0, 1e-9);
  // Rejected commands do not feed the watchdog.
  r.tick(60);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kDamping);
}

TEST(Bridge, SoftJointLimitsAndHardLimitFault) {
  Rig r(quickConfig());
  r.enable();
  JointCommand cmd = r.hold(40.0, 1.0);
  const double q_max = r.cfg.joints[2].q_max_rad;  // FR_calf -0.888
  cmd.q_rad[2] = q_max + 0.25;                     // inside the acceptance margin
  r.run(cmd, 1500);
  EXPECT_GT(r.bridge->diagnostics().joints[2].soft_limit_ticks, 0u);
  // Equilibrium between the PD pull and the soft stop spring (kp 100 past the limit):
  // it must settle well short of the commanded target.
  EXPECT_LT(r.bridge->states().q_rad[2], q_max + 0.1);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kRunning);
  // An external push beyond limit + margin latches a joint-limit fault.
  r.emu->setExternalTorque(2, 200.0);
  r.run(cmd, 300);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kFault);
  EXPECT_TRUE(r.bridge->diagnostics().faults & kFaultJointLimit);
  EXPECT_TRUE(r.bridge->diagnostics().fault_joints & (1u << 2));
}

TEST(Bridge, TorqueClampBoundsPredictedTorque) {
  Rig r(quickConfig());
  r.enable();
  JointCommand cmd = r.hold(200.0, 0.0);
  cmd.q_rad[1] = rest(1) + 0.5;  // 100 Nm demanded, FR_thigh tau_max 23.7
  r.run(cmd, 1);
  const auto& mc = r.bridge->lastMotorCommand(1);
  const double q = r.bridge->states().q_rad[1];
  EXPECT_LE(std::abs(mc.kp_Nm_per_rad * (mc.p_rad - q)), 23.7 + 1e-9);
  EXPECT_GT(r.bridge->diagnostics().joints[1].torque_clamps, 0u);
  r.run(cmd, 500);
  EXPECT_LE(std::abs(r.emu->state(1).tau_Nm), 23.7 + 0.1);
}

TEST(Bridge, LatchedMotorFaultNeedsExplicitReset) {
  Rig r(quickConfig());
  r.enable();
  JointCommand cmd = r.hold();
  r.run(cmd, 50);
  r.emu->faults(7).error_code = 1;  // over temperature
  r.emu->faults(7).temperature_C = 90;
  r.run(cmd, 3);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kFault);
  EXPECT_TRUE(r.bridge->diagnostics().faults & kFaultOverTemperature);
  EXPECT_TRUE(r.bridge->diagnostics().fault_joints & (1u << 7));
  EXPECT_DOUBLE_EQ(r.bridge->diagnostics().joints[7].temperature_C, 90.0);
  // Damping while faulted, even with fresh commands.
  r.run(cmd, 10);
  EXPECT_DOUBLE_EQ(r.bridge->lastMotorCommand(0).kp_Nm_per_rad, 0.0);
  // Cause gone: still latched.
  r.emu->faults(7) = MotorFaults{};
  r.run(cmd, 10);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kFault);
  r.bridge->resetFaults();
  r.run(cmd, 3);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kRunning);
  EXPECT_EQ(r.bridge->diagnostics().faults, 0u);
  // Reset while the cause persists re-latches.
  r.emu->faults(3).error_code = 2;
  r.run(cmd, 3);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kFault);
  r.bridge->resetFaults();
  r.run(cmd, 3);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kFault);
  EXPECT_TRUE(r.bridge->diagnostics().faults & kFaultMotorError);
}

TEST(Bridge, EstopLatchesUntilReleasedAndReset) {
  Rig r(quickConfig());
  r.enable();
  JointCommand cmd = r.hold();
  r.run(cmd, 20);
  r.bridge->setEstop(true);
  r.run(cmd, 1);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kFault);
  EXPECT_TRUE(r.bridge->diagnostics().faults & kFaultEStop);
  r.bridge->resetFaults();
  r.run(cmd, 5);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kFault);
  r.bridge->setEstop(false);
  r.run(cmd, 5);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kFault);  // still latched
  r.bridge->resetFaults();
  r.run(cmd, 5);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kRunning);
  // E-stop blocks enabling.
  Rig r2(quickConfig());
  r2.bridge->setEstop(true);
  r2.bridge->requestEnable();
  r2.tick(5);
  EXPECT_EQ(r2.bridge->mode(), BridgeMode::kDisabled);
  EXPECT_EQ(r2.emu->state(0).enters, 0u);
}

TEST(Bridge, StartupRampScalesGainsLinearly) {
  BridgeConfig c = quickConfig();
  c.ramp_s = 0.5;
  Rig r(c);
  r.enable();
  JointCommand cmd = r.hold(40.0, 2.0);
  r.run(cmd, 1);
  EXPECT_NEAR(r.bridge->lastMotorCommand(1).kp_Nm_per_rad, 0.0, 1e-9);
  r.run(cmd, 250);
  EXPECT_NEAR(r.bridge->lastMotorCommand(1).kp_Nm_per_rad, 20.0, 0.2);
  EXPECT_NEAR(r.bridge->diagnostics().ramp, 0.5, 0.01);
  r.run(cmd, 300);
  EXPECT_NEAR(r.bridge->lastMotorCommand(1).kp_Nm_per_rad, 40.0, 1e-9);
  EXPECT_NEAR(r.bridge->lastMotorCommand(1).kd_Nms_per_rad, 2.0, 1e-9);
}

TEST(Bridge, DisableDampsThenExitsMotorMode) {
  Rig r(quickConfig());
  r.enable();
  r.run(r.hold(), 50);
  r.bridge->requestDisable();
  r.tick();
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kDisabling);
  r.tick(100);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kDisabling);
  EXPECT_DOUBLE_EQ(r.bridge->lastMotorCommand(0).kp_Nm_per_rad, 0.0);
  for (int i = 0; i < kNumJoints; ++i) EXPECT_TRUE(r.emu->state(i).motor_mode);
  r.tick(250);  // 0.3 s damping in total
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kDisabled);
  r.tick(2);
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_FALSE(r.emu->state(i).motor_mode) << i;
    EXPECT_EQ(r.emu->state(i).exits, 1u);
    EXPECT_DOUBLE_EQ(r.emu->state(i).command.kp_Nm_per_rad, 0.0);  // zero command before FD
  }
  // While disabled only zero-torque polls go out (50 Hz): states stay fresh, no motor mode.
  const uint64_t tx = r.bridge_ep->counters(0).tx_frames;
  r.tick(100);
  EXPECT_EQ(r.bridge_ep->counters(0).tx_frames - tx, 5u * 3u);  // 5 polls x 3 motors on bus 0
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_FALSE(r.emu->state(i).motor_mode);
    EXPECT_EQ(r.emu->state(i).enters, 1u);
    EXPECT_DOUBLE_EQ(r.emu->state(i).command.kp_Nm_per_rad, 0.0);
  }
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kDisabled);
  // Re-enable works.
  r.enable();
}

TEST(Bridge, SilentMotorFaultsEnableAndRunning) {
  {
    Rig r(quickConfig());
    r.emu->faults(10).silent = true;
    r.bridge->requestEnable();
    r.tick(600);
    EXPECT_EQ(r.bridge->mode(), BridgeMode::kFault);
    EXPECT_TRUE(r.bridge->diagnostics().faults & kFaultEnableTimeout);
    EXPECT_EQ(r.bridge->diagnostics().fault_joints, 1u << 10);
  }
  {
    Rig r(quickConfig());
    r.enable();
    r.run(r.hold(), 20);
    r.emu->faults(5).silent = true;
    r.run(r.hold(), 19);
    EXPECT_EQ(r.bridge->mode(), BridgeMode::kRunning);
    r.run(r.hold(), 3);
    EXPECT_EQ(r.bridge->mode(), BridgeMode::kFault);
    EXPECT_TRUE(r.bridge->diagnostics().faults & kFaultReplyTimeout);
    EXPECT_EQ(r.bridge->diagnostics().fault_joints, 1u << 5);
  }
}

TEST(Bridge, DroppedAndLateRepliesAreCountedNotFatal) {
  Rig r(quickConfig());
  r.enable();
  r.emu->faults(0).drop_probability = 0.3;
  r.emu->faults(1).reply_delay_ns = 3000000;  // 3 ms late, below the 20 ms reply timeout
  r.run(r.hold(), 1000);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kRunning);
  const auto& d = r.bridge->diagnostics();
  EXPECT_GT(d.joints[0].missed_replies, 200u);
  EXPECT_LT(d.joints[0].missed_replies, 400u);
  EXPECT_LT(d.joints[2].missed_replies, 3u);
  EXPECT_GT(d.joints[1].replies, 990u);
}

TEST(Bridge, BusOffLatchesFault) {
  Rig r(quickConfig());
  r.enable();
  r.run(r.hold(), 10);
  r.net.setBusOff(2, true);
  r.run(r.hold(), 2);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kFault);
  EXPECT_TRUE(r.bridge->diagnostics().faults & kFaultBusOff);
  EXPECT_EQ(r.bridge->diagnostics().buses[2].bus_off_events, 1u);
}

TEST(Bridge, PersistentEnobufsOnAnOverloadedBusFaults) {
  // 12 motors on one bus at 1 kHz need ~3.2 ms of wire time per 1 ms tick.
  BridgeConfig c = defaultBridgeConfig(1);
  c.ramp_s = 0;
  c.spring.enabled = false;
  Rig r(c, 1, 10);
  r.bridge->requestEnable();
  r.tick(3);
  r.run(r.hold(), 300);
  EXPECT_GT(r.bridge->diagnostics().buses[0].tx_no_buffer, 0u);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kFault);
  // The ENOBUFS streak itself must latch the queue fault (a reply timeout alone does not count).
  EXPECT_TRUE(r.bridge->diagnostics().faults & kFaultTxQueue) << r.bridge->diagnostics().faults;
  // The same layout at 4 buses is fine.
  Rig ok(c.rate_Hz == 1000 ? quickConfig() : c);
  ok.enable();
  ok.run(ok.hold(), 300);
  EXPECT_EQ(ok.bridge->mode(), BridgeMode::kRunning);
  for (int b = 0; b < 4; ++b) EXPECT_EQ(ok.bridge->diagnostics().buses[b].tx_no_buffer, 0u);
}

TEST(Bridge, FeedforwardProfileExecutedLocallyInItsWindow) {
  Rig r(quickConfig());
  r.enable();
  FeedforwardProfile ff;
  ff.nominal_dt_s = 0.01;
  ff.nominal_Nm.assign(20, {4.0, -2.0, 6.0, 0.0});  // 0.2 s of constant sagittal torque
  ff.t_touchdown_s = 0.0;
  ff.t_takeoff_s = 0.0;
  ASSERT_TRUE(r.bridge->setFeedforward(ff, r.t + 10000000));  // starts in 10 ms
  r.tick(5);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kDamping);  // a profile alone is no input
  const JointCommand zero_gains = r.hold(0.0, 1.0);   // damping only: motor torque = profile
  r.run(zero_gains, 3);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kRunning);
  EXPECT_DOUBLE_EQ(r.bridge->lastMotorCommand(1).t_ff_Nm, 0.0);
  r.run(zero_gains, 52);
  // Each 3D joint gets half of its sagittal pair: front thigh 3, hind thigh 2, hind calf -1.
  EXPECT_NEAR(r.bridge->lastMotorCommand(jointIndex(kFR, kThigh)).t_ff_Nm, 3.0, 1e-9);
  EXPECT_NEAR(r.bridge->lastMotorCommand(jointIndex(kRL, kThigh)).t_ff_Nm, 2.0, 1e-9);
  EXPECT_NEAR(r.bridge->lastMotorCommand(jointIndex(kRR, kCalf)).t_ff_Nm, -1.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.bridge->lastMotorCommand(jointIndex(kFL, kHip)).t_ff_Nm, 0.0);
  r.run(zero_gains, 200);  // past the end: no torque
  EXPECT_DOUBLE_EQ(r.bridge->lastMotorCommand(1).t_ff_Nm, 0.0);
  r.tick(60);  // commands stop: watchdog 50 ms -> damping
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kDamping);
  EXPECT_DOUBLE_EQ(r.bridge->lastMotorCommand(1).t_ff_Nm, 0.0);
  // Invalid profile rejected.
  FeedforwardProfile bad = ff;
  bad.nominal_Nm[3][0] = std::nan("");
  EXPECT_FALSE(r.bridge->setFeedforward(bad, r.t));
  bad = ff;
  bad.nominal_Nm[3][0] = 500.0;
  EXPECT_FALSE(r.bridge->setFeedforward(bad, r.t));
  r.tick();
  EXPECT_EQ(r.bridge->diagnostics().feedforward_rejected, 2u);
}

TEST(Bridge, TickDoesNotAllocate) {
  BridgeConfig c = defaultBridgeConfig(4);  // spring and ramp on
  Rig r(c);
  r.enable();
  FeedforwardProfile ff;
  ff.t_touchdown_s = 0.0;
  ff.t_takeoff_s = 0.3;
  ff.means_s = FeedforwardProfile::evenlySpacedMeans(0.0, 0.3, 12);
  ff.weights.assign(12, 0.05);
  ASSERT_TRUE(r.bridge->setFeedforward(ff, r.t));
  const JointCommand cmd = r.hold();
  long during = 0;
  for (int i = 0; i < 500; ++i) {
    r.bridge->setJointCommand(cmd, r.t + r.cfg.periodNs());
    r.t += r.cfg.periodNs();
    r.net.setTime(r.t);
    r.emu->step(r.t);
    const long before = g_allocations.load();
    r.bridge->tick(r.t);
    during += g_allocations.load() - before;
  }
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kRunning);
  EXPECT_EQ(during, 0);
}

TEST(Bridge, OverrunsCountedAndDeterministic) {
  auto run = [] {
    Rig r(quickConfig());
    r.enable();
    r.emu->faults(4).drop_probability = 0.2;
    r.run(r.hold(), 300);
    return r.bridge->states().q_rad;
  };
  EXPECT_EQ(run(), run());
  Rig r(quickConfig());
  r.enable();
  r.t += 3 * r.cfg.periodNs();  // a late tick
  r.tick();
  EXPECT_EQ(r.bridge->diagnostics().overruns, 1u);
  EXPECT_EQ(r.bridge->diagnostics().max_period_ns, 4 * r.cfg.periodNs());
}

TEST(Bridge, ConfigValidation) {
  BridgeConfig c = defaultBridgeConfig(4);
  c.rate_Hz = 2000;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = defaultBridgeConfig(4);
  c.joints[3].motor_id = c.joints[4].motor_id;
  c.joints[3].bus = c.joints[4].bus;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = defaultBridgeConfig(4);
  c.joints[0].model = "AK99";
  EXPECT_THROW(c.validate(), std::invalid_argument);
  // Transport with too few buses.
  VirtualCanNetwork net;
  EXPECT_THROW(Bridge(defaultBridgeConfig(4), net.createEndpoint()), std::invalid_argument);
}

TEST(Bridge, CommandModesPassiveAndDamping) {
  BridgeConfig c = quickConfig();
  c.spring.enabled = true;
  Rig r(c);
  r.enable();
  JointCommand cmd = r.hold(30.0, 1.0);
  cmd.mode = CommandMode::kPassive;
  r.run(cmd, 5);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kRunning);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_DOUBLE_EQ(r.bridge->lastMotorCommand(j).kp_Nm_per_rad, 0.0);
    EXPECT_DOUBLE_EQ(r.bridge->lastMotorCommand(j).kd_Nms_per_rad, 0.0);
    EXPECT_DOUBLE_EQ(r.bridge->lastMotorCommand(j).t_ff_Nm, 0.0);
  }
  cmd.mode = CommandMode::kDamping;
  r.run(cmd, 5);
  EXPECT_DOUBLE_EQ(r.bridge->lastMotorCommand(1).kp_Nm_per_rad, 0.0);
  EXPECT_NEAR(r.bridge->lastMotorCommand(1).kd_Nms_per_rad, 1.0, 1e-12);
  cmd.mode = static_cast<CommandMode>(7);
  EXPECT_FALSE(r.bridge->setJointCommand(cmd, r.t));
}

TEST(Bridge, DisabledPollingKeepsStatesObservableWithoutTorque) {
  BridgeConfig c = quickConfig();
  Rig r(c);
  r.emu->setExternalTorque(1, 0.02);  // the thigh drifts under a load, drives not enabled
  r.tick(200);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kDisabled);
  EXPECT_TRUE(r.bridge->states().valid[1]);
  EXPECT_GT(r.bridge->diagnostics().joints[1].replies, 5u);
  EXPECT_NEAR(r.bridge->states().q_rad[1], r.emu->state(1).p_rad,
              0.03);  // last reply, <= 20 ms old
  EXPECT_GT(r.emu->state(1).p_rad, rest(1) + 0.01);
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_FALSE(r.emu->state(i).motor_mode);
    EXPECT_DOUBLE_EQ(r.emu->state(i).tau_Nm, 0.0);
  }
  c.disabled_poll_Hz = 0.0;
  Rig silent(c);
  silent.tick(100);
  EXPECT_EQ(silent.bridge_ep->counters(0).tx_frames, 0u);
  EXPECT_FALSE(silent.bridge->states().valid[0]);
}
