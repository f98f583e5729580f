#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "pronk/hw_bridge/emulator.hpp"

using namespace pronk;
using namespace pronk::hw_bridge;

namespace {

struct Rig {
  VirtualCanNetwork net;
  VirtualCanEndpoint* host;
  ActuatorEmulator emu;
  int64_t t = 0;
  explicit Rig(std::vector<EmulatedMotorParams> m)
      : net(), host(net.createEndpoint()), emu(net.createEndpoint(), std::move(m)) {}
  void send(uint8_t id, const uint8_t d[8]) {
    CanFrame f;
    f.id = id;
    f.dlc = 8;
    for (int i = 0; i < 8; ++i) f.data[i] = d[i];
    ASSERT_EQ(host->send(0, f), TxStatus::kOk);
  }
  void special(uint8_t id, can::Special s) {
    uint8_t d[8];
    can::specialFrame(s, d);
    send(id, d);
  }
  void command(uint8_t id, const can::MitCommand& c) {
    uint8_t d[8];
    can::packCommand(c, emu.params(0).model, d);
    send(id, d);
  }
  // Advances in 1 ms ticks; returns the replies received.
  int advance(int64_t dt_ns, can::MitReply* last = nullptr) {
    int n_total = 0;
    const int64_t end = t + dt_ns;
    while (t < end) {
      t += std::min<int64_t>(1000000, end - t);
      net.setTime(t);
      emu.step(t);
      RxFrame rx[32];
      const int n = host->receive(rx, 32, 0);
      for (int k = 0; k < n; ++k) {
        if (last) can::unpackReply(rx[k].frame.data, rx[k].frame.dlc, emu.params(0).model, last);
      }
      n_total += n;
    }
    return n_total;
  }
};

EmulatedMotorParams motor(uint8_t id) {
  EmulatedMotorParams p;
  p.motor_id = id;
  p.model = *can::findBuiltinModel("AK80-9");
  return p;
}

}  // namespace

TEST(Emulator, RepliesToEveryFrameWithIdInData0) {
  Rig r({motor(1), motor(2)});
  r.special(1, can::Special::kEnterMotorMode);
  r.special(2, can::Special::kEnterMotorMode);
  r.command(2, {});
  RxFrame rx[8];
  r.net.setTime(1000000);
  r.emu.step(1000000);
  r.net.setTime(2000000);
  const int n = r.host->receive(rx, 8, 0);
  ASSERT_EQ(n, 3);
  EXPECT_EQ(rx[0].frame.id, can::kMasterId);
  EXPECT_EQ(rx[0].frame.data[0], 1);
  EXPECT_EQ(rx[1].frame.data[0], 2);
  EXPECT_EQ(rx[2].frame.dlc, 8);
  EXPECT_TRUE(r.emu.state(0).motor_mode);
  EXPECT_EQ(r.emu.state(1).commands, 1u);
}

TEST(Emulator, ImpedanceLawReachesTargetAndMatchesStaticEquilibrium) {
  EmulatedMotorParams p = motor(1);
  p.spring_Nm_per_rad = 10.0;  // load spring, rest 0
  p.load_torque_Nm = 0.5;
  Rig r({p});
  r.special(1, can::Special::kEnterMotorMode);
  can::MitReply rep;
  const can::MitCommand c{1.0, 0.0, 30.0, 1.0, 2.0};
  for (int i = 0; i < 1500; ++i) {  // 1.5 s of 1 kHz commands
    r.command(1, c);
    r.advance(1000000, &rep);
  }
  // kp (1 - q) + t_ff - k q + load = 0 -> q = (kp + t_ff + load) / (kp + k)
  const auto dec = can::unpackCommand(
      [&] {
        static uint8_t d[8];
        can::packCommand(c, p.model, d);
        return d;
      }(),
      p.model);
  const double q_eq =
      (dec.kp_Nm_per_rad * dec.p_rad + dec.t_ff_Nm + 0.5) / (dec.kp_Nm_per_rad + 10.0);
  EXPECT_NEAR(r.emu.state(0).p_rad, q_eq, 1e-3);
  EXPECT_NEAR(rep.p_rad, q_eq, 2e-3);
  EXPECT_NEAR(r.emu.state(0).tau_Nm, 10.0 * q_eq - 0.5, 0.05);
  // A wrong sign in the law would drive away from the target; check it did not.
  EXPECT_GT(r.emu.state(0).p_rad, 0.5);
}

TEST(Emulator, TimeoutGoesLimpAfter25ms) {
  EmulatedMotorParams p = motor(1);
  p.spring_Nm_per_rad = 5.0;
  Rig r({p});
  r.special(1, can::Special::kEnterMotorMode);
  r.command(1, {0.5, 0, 50, 1, 0});
  r.advance(20000000);
  EXPECT_FALSE(r.emu.state(0).timed_out);
  EXPECT_GT(std::abs(r.emu.state(0).tau_Nm), 1.0);
  r.advance(10000000);  // 30 ms since the last command
  EXPECT_TRUE(r.emu.state(0).timed_out);
  EXPECT_DOUBLE_EQ(r.emu.state(0).tau_Nm, 0.0);
  EXPECT_DOUBLE_EQ(r.emu.state(0).command.kp_Nm_per_rad, 0.0);
  // A new command revives it.
  r.command(1, {0.5, 0, 50, 1, 0});
  r.advance(2000000);
  EXPECT_FALSE(r.emu.state(0).timed_out);
}

TEST(Emulator, NoTorqueOutsideMotorModeAndSetZero) {
  EmulatedMotorParams p = motor(1);
  p.initial_p_rad = 0.7;
  p.zero_silence_s = 0.5;
  Rig r({p});
  r.command(1, {0.0, 0, 50, 1, 0});
  r.advance(5000000);
  EXPECT_DOUBLE_EQ(r.emu.state(0).tau_Nm, 0.0);  // menu mode
  EXPECT_NEAR(r.emu.state(0).p_rad, 0.7, 1e-12);
  r.special(1, can::Special::kSetZero);
  can::MitReply rep;
  EXPECT_EQ(r.advance(2000000, &rep), 1);  // reply visible one step after it is sent
  EXPECT_NEAR(r.emu.state(0).p_rad, 0.0, 1e-12);
  // Silent after set-zero.
  r.command(1, {});
  EXPECT_EQ(r.advance(100000000), 0);
  r.advance(500000000);
  r.command(1, {});
  EXPECT_EQ(r.advance(2000000, &rep), 1);
  EXPECT_NEAR(rep.p_rad, 0.0, 1e-3);
}

TEST(Emulator, FaultInjection) {
  Rig r({motor(1), motor(2), motor(3)});
  r.emu.faults(0).drop_probability = 0.5;
  r.emu.faults(1).silent = true;
  r.emu.faults(2).error_code = 2;
  r.emu.faults(2).temperature_C = 95.0;
  for (uint8_t id = 1; id <= 3; ++id) r.special(id, can::Special::kEnterMotorMode);
  int from[4] = {0, 0, 0, 0};
  can::MitReply rep{};
  for (int i = 0; i < 400; ++i) {
    for (uint8_t id = 1; id <= 3; ++id) r.command(id, {0.2, 0, 20, 0.5, 0});
    r.t += 1000000;
    r.net.setTime(r.t);
    r.emu.step(r.t);
    RxFrame rx[16];
    const int n = r.host->receive(rx, 16, 0);
    for (int k = 0; k < n; ++k) {
      ++from[rx[k].frame.data[0]];
      if (rx[k].frame.data[0] == 3)
        can::unpackReply(rx[k].frame.data, 8, r.emu.params(2).model, &rep);
    }
  }
  EXPECT_GT(from[1], 140);  // ~50 % of 403
  EXPECT_LT(from[1], 260);
  EXPECT_EQ(from[2], 0);
  EXPECT_GE(from[3], 400);
  EXPECT_EQ(rep.error_code, 2);
  EXPECT_DOUBLE_EQ(rep.temperature_C, 95.0);
  EXPECT_DOUBLE_EQ(r.emu.state(2).tau_Nm, 0.0);  // drive cuts torque on error
  EXPECT_DOUBLE_EQ(r.emu.state(1).tau_Nm, 0.0);
}

TEST(Emulator, LateRepliesArriveLate) {
  Rig r({motor(1)});
  r.emu.faults(0).reply_delay_ns = 5000000;
  r.special(1, can::Special::kEnterMotorMode);
  // Processed at 1 ms, due at 6 ms, on the wire 135 us -> visible at the 7 ms step.
  EXPECT_EQ(r.advance(6000000), 0);
  EXPECT_EQ(r.advance(1000000), 1);
}

// Which of 200 commands got a reply (one tick late), for a drop probability and an RNG seed.
static std::vector<bool> replyPattern(double drop_probability, uint64_t seed) {
  VirtualCanNetwork net;
  VirtualCanEndpoint* host = net.createEndpoint();
  ActuatorEmulator emu(net.createEndpoint(), {motor(1)}, 25000, seed);
  emu.faults(0).drop_probability = drop_probability;
  std::vector<bool> replied;
  int64_t t = 0;
  for (int i = 0; i < 200; ++i) {
    CanFrame f;
    f.id = 1;
    f.dlc = 8;
    can::packCommand({}, emu.params(0).model, f.data);
    EXPECT_EQ(host->send(0, f), TxStatus::kOk);
    t += 1000000;
    net.setTime(t);
    emu.step(t);
    RxFrame rx[8];
    const int n = host->receive(rx, 8, 0);
    EXPECT_LE(n, 1);
    replied.push_back(n == 1);  // a reply is on the wire until the next step
  }
  t += 1000000;
  net.setTime(t);
  RxFrame rx[8];
  replied.push_back(host->receive(rx, 8, 0) == 1);
  return replied;
}

static int replyCount(const std::vector<bool>& v) {
  return int(std::count(v.begin(), v.end(), true));
}

TEST(Emulator, DeterministicForSeed) {
  const std::vector<bool> a = replyPattern(0.3, 7);
  // Same seed: the same replies dropped, frame by frame.
  EXPECT_EQ(a, replyPattern(0.3, 7));
  // Another seed: another pattern.
  EXPECT_NE(a, replyPattern(0.3, 8));
  // The drop rate is applied: some but not all replies (200 x 0.7 = 140, sigma 6.5).
  EXPECT_GT(replyCount(a), 110);
  EXPECT_LT(replyCount(a), 170);
  // No drops without a drop probability, all dropped at 1.
  EXPECT_EQ(replyCount(replyPattern(0.0, 7)), 200);
  EXPECT_EQ(replyCount(replyPattern(1.0, 7)), 0);
}
