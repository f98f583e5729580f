// Safety limits without DDS (issue: the watchdog, the e-stop and the profile limits must hold
// against any message): pronk::checkFeedforward (every rejection reason, the torque bound is an
// upper bound and not a loose one), FeedforwardProfile::evaluate with a tiny grid step, the
// bridge's watchdog against loaded profiles in virtual time, the profile lifetime, the
// calibration keys of the limits.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pronk/common/config.hpp"
#include "pronk/common/feedforward.hpp"
#include "pronk/hw_bridge/bridge.hpp"
#include "pronk/hw_bridge/calibration.hpp"
#include "pronk/hw_bridge/emulator.hpp"
#include "pronk/hw_bridge/virtual_bus.hpp"

using namespace pronk;
using namespace pronk::hw_bridge;

namespace {

double restAngle(int j) {
  const int k = j % kJointsPerLeg;
  return k == kThigh ? kRestThighRad : k == kCalf ? kRestCalfRad : 0.0;
}

FeedforwardLimits testLimits() {
  FeedforwardLimits l;
  l.max_abs_torque_Nm = {100.0, 100.0, 100.0, 100.0};
  return l;
}

FeedforwardProfile strideProfile() {
  FeedforwardProfile p;
  p.t_touchdown_s = 0.1;
  p.t_takeoff_s = 0.35;
  p.variance_s2 = 4e-4;
  p.means_s = FeedforwardProfile::evenlySpacedMeans(0.1, 0.35, 24);
  p.weights.assign(24, 0.2);
  p.nominal_dt_s = 0.004;
  p.nominal_Nm.assign(150, {10.0, -5.0, 8.0, -3.0});
  return p;
}

// Bridge on the virtual bus with emulated drives, stepped in virtual time.
struct Rig {
  BridgeConfig cfg;
  VirtualCanNetwork net;
  std::unique_ptr<ActuatorEmulator> emu;
  std::unique_ptr<Bridge> bridge;
  int64_t t = 0;
  static VirtualCanNetwork::Options opts() {
    VirtualCanNetwork::Options o;
    o.num_buses = 4;
    return o;
  }
  explicit Rig(BridgeConfig c) : cfg(c), net(opts()) {
    VirtualCanEndpoint* ep = net.createEndpoint();
    emu = std::make_unique<ActuatorEmulator>(net.createEndpoint(), emulatedMotors(cfg));
    bridge = std::make_unique<Bridge>(cfg, ep);
  }
  void tick(int n = 1) {
    for (int i = 0; i < n; ++i) {
      t += cfg.periodNs();
      net.setTime(t);
      emu->step(t);
      bridge->tick(t);
    }
  }
  JointCommand zeroGainCommand() const {  // PD at rest, damping only: motor torque = profile
    JointCommand c;
    for (int j = 0; j < kNumJoints; ++j) {
      c.q_rad[j] = restAngle(j);
      c.kd_Nms_per_rad[j] = 1.0;
    }
    return c;
  }
  void run(const JointCommand& c, int n) {
    for (int i = 0; i < n; ++i) {
      bridge->setJointCommand(c, t + cfg.periodNs());
      tick();
    }
  }
  double maxFeedforwardNm() const {
    double m = 0.0;
    for (int j = 0; j < kNumJoints; ++j)
      m = std::max(m, std::abs(bridge->lastMotorCommand(j).t_ff_Nm));
    return m;
  }
};

BridgeConfig quickConfig() {
  BridgeConfig c = defaultBridgeConfig(4);
  c.ramp_s = 0.0;
  c.spring.enabled = false;
  return c;
}

}  // namespace

TEST(FeedforwardEvaluate, TinyTimeStepGivesNoNominalTorqueInsteadOfTheFirstSample) {
  FeedforwardProfile p;
  p.nominal_dt_s = 1e-300;
  p.nominal_Nm = {{40.0, 40.0, 40.0, 40.0}, {1.0, 1.0, 1.0, 1.0}};
  // t / dt = inf: before the fix the conversion to an index was undefined (x86: index 0, the
  // first sample held forever). Outside the grid the nominal part is zero.
  for (double t : {1e-3, 0.5, 10.0}) {
    const auto u = p.evaluate(t);
    for (double v : u) EXPECT_EQ(v, 0.0) << "t = " << t;
  }
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.nominal_dt_s = 1e-3;
  EXPECT_NO_THROW(p.validate());
  EXPECT_EQ(p.evaluate(1.5e-3)[0], 1.0);
  EXPECT_EQ(p.evaluate(2.5e-3)[0], 0.0);
  p.variance_s2 = 1e-300;  // Gaussian peak not finite
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

TEST(CheckFeedforward, EveryReasonIsReportedAndNamed) {
  const FeedforwardLimits lim = testLimits();
  auto reason = [&](const FeedforwardProfile& p) { return checkFeedforward(p, lim).reason; };
  FeedforwardProfile ok = strideProfile();
  EXPECT_EQ(reason(ok), FeedforwardReject::kNone) << checkFeedforward(ok, lim).detail;
  EXPECT_NEAR(checkFeedforward(ok, lim).window_end_s, 0.6, 1e-12);  // 150 x 4 ms

  FeedforwardProfile p = ok;
  p.weights.pop_back();
  EXPECT_EQ(reason(p), FeedforwardReject::kShape);
  p = ok;
  p.means_s.assign(100000, 0.2);
  p.weights.assign(100000, 0.0);
  EXPECT_EQ(reason(p), FeedforwardReject::kColumns);
  p = ok;
  p.nominal_Nm.assign(300000, {0.0, 0.0, 0.0, 0.0});
  EXPECT_EQ(reason(p), FeedforwardReject::kSamples);
  p = ok;
  p.nominal_Nm[77][2] = std::nan("");
  EXPECT_EQ(reason(p), FeedforwardReject::kNonFinite);
  p = ok;
  p.means_s[3] = INFINITY;
  EXPECT_EQ(reason(p), FeedforwardReject::kNonFinite);
  p = ok;
  p.nominal_dt_s = 1e-300;
  EXPECT_EQ(reason(p), FeedforwardReject::kTimeStep);
  p.nominal_dt_s = 0.0;  // samples without a grid step
  EXPECT_EQ(reason(p), FeedforwardReject::kTimeStep);
  p.nominal_dt_s = -0.01;
  EXPECT_EQ(reason(p), FeedforwardReject::kTimeStep);
  p = ok;
  p.variance_s2 = 0.0;
  EXPECT_EQ(reason(p), FeedforwardReject::kVariance);
  p = ok;
  p.nominal_dt_s = 0.05;
  p.nominal_Nm.resize(1000);  // 50 s
  EXPECT_EQ(reason(p), FeedforwardReject::kWindow);
  p = ok;
  p.nominal_Nm.assign(1, {40.0, 40.0, 40.0, 40.0});
  p.nominal_dt_s = 1000.0;  // the watchdog repro: a 1000 s window from one sample
  EXPECT_EQ(reason(p), FeedforwardReject::kTimeStep);
  p = ok;
  p.t_takeoff_s = 0.05;  // before touchdown
  EXPECT_EQ(reason(p), FeedforwardReject::kWindow);
  p = ok;
  p.nominal_Nm[101][0] = 1000.0;  // one spike between any 201 sampling points
  EXPECT_EQ(reason(p), FeedforwardReject::kTorque);
  p = ok;
  p.nominal_Nm[101][0] = -1000.0;  // the sign does not matter
  EXPECT_EQ(reason(p), FeedforwardReject::kTorque);
  p = ok;
  p.weights[7] = -6.0;  // one Gaussian: 6 x 19.9 = 120 N m peak
  EXPECT_EQ(reason(p), FeedforwardReject::kTorque);
  EXPECT_NE(checkFeedforward(p, lim).detail.find("column 7"), std::string::npos);
  for (int r = 0; r < int(FeedforwardReject::kCount); ++r)
    EXPECT_STRNE(feedforwardRejectName(FeedforwardReject(r)), "?");
}

TEST(CheckFeedforward, TorqueBoundHoldsOnADenseGridAndIsNotLoose) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> w(-1.0, 1.0), nom(-20.0, 20.0);
  FeedforwardLimits lim = testLimits();
  lim.max_abs_torque_Nm.fill(1e9);
  for (int trial = 0; trial < 20; ++trial) {
    FeedforwardProfile p = strideProfile();
    for (double& x : p.weights) x = w(rng);
    for (auto& row : p.nominal_Nm)
      for (double& v : row) v = nom(rng);
    const FeedforwardCheck c = checkFeedforward(p, lim);
    ASSERT_TRUE(c.ok()) << c.detail;
    std::array<double, 4> seen{};
    for (double t = -0.01; t <= 0.62; t += 1e-5) {
      const auto u = p.evaluate(t);
      for (int i = 0; i < 4; ++i) seen[i] = std::max(seen[i], std::abs(u[i]));
    }
    // Upper bound on every input, and close to the true maximum (slope margin only).
    for (int i = 0; i < 4; ++i) {
      EXPECT_LE(seen[i], c.torque_bound_Nm[i] + 1e-9) << "input " << i;
      EXPECT_LE(c.torque_bound_Nm[i], 1.1 * seen[i] + 0.5) << "input " << i;
    }
  }
  // Gaussians only: the grid maximum plus a small slope margin. A nominal torque cancelling the
  // Gaussians is not refused (the old sum-of-maxima bound would have).
  FeedforwardProfile g = strideProfile();
  g.nominal_Nm.clear();
  g.weights.assign(24, 0.5);
  const FeedforwardCheck c = checkFeedforward(g, lim);
  double seen = 0.0;
  for (double t = 0.1; t <= 0.35; t += 1e-6) seen = std::max(seen, std::abs(g.evaluate(t)[0]));
  EXPECT_LE(seen, c.torque_bound_Nm[0]);
  EXPECT_LE(c.torque_bound_Nm[0], 1.1 * seen);
  FeedforwardLimits tight = testLimits();
  FeedforwardProfile cancel = g;
  cancel.weights.assign(24, 4.0);  // Gaussian sums near the 100 N m limit on every input
  cancel.nominal_dt_s = 1e-3;
  cancel.nominal_Nm.resize(600);
  for (std::size_t k = 0; k < cancel.nominal_Nm.size(); ++k) {
    const double t = (double(k) + 0.5) * 1e-3;
    const auto u = cancel.evaluate(t);
    for (int i = 0; i < 4; ++i) cancel.nominal_Nm[k][i] = -u[i];  // nominal = -Gaussians
  }
  double net = 0.0;
  for (double t = 0.0; t <= 0.6; t += 1e-5) net = std::max(net, std::abs(cancel.evaluate(t)[0]));
  const FeedforwardCheck cc = checkFeedforward(cancel, tight);
  EXPECT_TRUE(cc.ok()) << cc.detail << " (net torque at most " << net << " N m)";
  EXPECT_GE(cc.torque_bound_Nm[0], net);
}

TEST(BridgeSafety, LimitsFromJointClamps) {
  BridgeConfig c = defaultBridgeConfig(4);
  const FeedforwardLimits l = c.feedforwardLimits();
  // Sagittal input = 2 joints x 1/2 share: factor 2 x 23.7 N m / 0.5 on the thighs, 35.55 calves.
  EXPECT_DOUBLE_EQ(l.max_abs_torque_Nm[kFrontThigh], 2.0 * 23.7 / 0.5);
  EXPECT_DOUBLE_EQ(l.max_abs_torque_Nm[kHindCalf], 2.0 * 35.55 / 0.5);
}

TEST(BridgeSafety, WithoutFreshCommandsDampingWithinTheWatchdogWhateverProfileIsLoaded) {
  Rig r(quickConfig());
  r.bridge->requestEnable();
  r.tick(5);
  ASSERT_EQ(r.bridge->mode(), BridgeMode::kDamping);
  // A valid profile alone (1.5 s of 40 N m sagittal torque) does not start the bridge.
  FeedforwardProfile ff;
  ff.nominal_dt_s = 0.01;
  ff.nominal_Nm.assign(150, {40.0, 40.0, 40.0, 40.0});
  ASSERT_TRUE(r.bridge->setFeedforward(ff, r.t));
  r.tick(300);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kDamping);
  EXPECT_EQ(r.maxFeedforwardNm(), 0.0);
  // With commands a profile runs (a mild one: 2 N m per joint against damping) ...
  ff.nominal_Nm.assign(150, {4.0, 4.0, 4.0, 4.0});
  ASSERT_TRUE(r.bridge->setFeedforward(ff, r.t));
  r.run(r.zeroGainCommand(), 100);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kRunning);
  EXPECT_NEAR(r.bridge->lastMotorCommand(jointIndex(kFR, kThigh)).t_ff_Nm, 2.0, 1e-9);
  // ... and when they stop, damping within the watchdog period although the profile goes on.
  const int wd_ticks = int(r.cfg.watchdog_timeout_s * r.cfg.rate_Hz);
  int ticks = 0;
  while (r.bridge->mode() == BridgeMode::kRunning && ticks < 10 * wd_ticks) {
    r.tick();
    ++ticks;
  }
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kDamping);
  EXPECT_LE(ticks, wd_ticks + 1);
  EXPECT_EQ(r.maxFeedforwardNm(), 0.0);
  EXPECT_EQ(r.bridge->diagnostics().watchdog_trips, 1u);
}

TEST(BridgeSafety, ProfileLifetimeAndReasonsCounted) {
  Rig r(quickConfig());
  r.bridge->requestEnable();
  r.tick(5);
  FeedforwardProfile ff;
  ff.nominal_dt_s = 0.01;
  ff.nominal_Nm.assign(20, {4.0, 4.0, 4.0, 4.0});
  FeedforwardCheck c;
  EXPECT_FALSE(r.bridge->setFeedforward(ff, r.t + 5'000'000'000, &c));  // starts in 5 s
  EXPECT_EQ(c.reason, FeedforwardReject::kStartTime);
  EXPECT_FALSE(r.bridge->setFeedforward(ff, r.t - 1'000'000'000, &c));  // ended 0.8 s ago
  EXPECT_EQ(c.reason, FeedforwardReject::kStartTime);
  EXPECT_TRUE(r.bridge->setFeedforward(ff, r.t + 500'000'000, &c));
  FeedforwardProfile spike = ff;
  spike.nominal_Nm[11][1] = 1000.0;
  EXPECT_FALSE(r.bridge->setFeedforward(spike, r.t, &c));
  EXPECT_EQ(c.reason, FeedforwardReject::kTorque);
  r.bridge->countFeedforwardRejection(FeedforwardReject::kMalformed);
  r.tick();
  const Diagnostics& d = r.bridge->diagnostics();
  EXPECT_EQ(d.feedforward_rejected, 4u);
  EXPECT_EQ(d.feedforward_rejected_by[size_t(FeedforwardReject::kStartTime)], 2u);
  EXPECT_EQ(d.feedforward_rejected_by[size_t(FeedforwardReject::kTorque)], 1u);
  EXPECT_EQ(d.feedforward_rejected_by[size_t(FeedforwardReject::kMalformed)], 1u);
}

TEST(BridgeSafety, EstopBeforeEnableSendsNoMotorFrame) {
  Rig r(quickConfig());
  r.bridge->setEstop(true);
  r.bridge->requestEnable();
  r.run(r.zeroGainCommand(), 200);
  EXPECT_EQ(r.bridge->mode(), BridgeMode::kDisabled);
  EXPECT_EQ(r.bridge->diagnostics().motor_mode_requests, 0u);
  EXPECT_EQ(r.bridge->diagnostics().enabled_command_frames, 0u);
}

TEST(BridgeSafety, CalibrationKeysOfTheLimitsAreStrict) {
  const std::string dir = PRONK_HW_CONFIG_DIR;
  const HardwareSetup s = loadHardwareSetup(dir + "/vcan_4bus.yaml");
  EXPECT_EQ(s.bridge.feedforward.max_columns, 64);
  EXPECT_DOUBLE_EQ(s.bridge.feedforward.max_window_s, 2.0);
  EXPECT_DOUBLE_EQ(s.bridge.estop_wait_s, 1.0);
  const YAML::Node base = YAML::LoadFile(dir + "/vcan_4bus.yaml");
  auto expectError = [&](const YAML::Node& n, const std::string& key) {
    try {
      hardwareSetupFromYaml(n, "");
      ADD_FAILURE() << "no error for " << key;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  YAML::Node n = YAML::Clone(base);
  n["feedforward"]["max_window_s"] = 100.0;
  expectError(n, "feedforward.max_window_s");
  n = YAML::Clone(base);
  n["feedforward"]["max_colums"] = 10;
  expectError(n, "feedforward.max_colums");
  n = YAML::Clone(base);
  n["feedforward"]["dt_max_s"] = 1e-5;  // below dt_min_s
  expectError(n, "feedforward.dt_max_s");
  n = YAML::Clone(base);
  n["safety"]["estop_wait_s"] = -1.0;
  expectError(n, "safety.estop_wait_s");
}
