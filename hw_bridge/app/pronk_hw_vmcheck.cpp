// pronk-hw-vmcheck: end-to-end check of the bridge over real SocketCAN
// (run inside the QEMU VM against pronk-can-emulator on vcan0..vcan3).
// Phases: enable -> command/reply exchange on every bus -> inputs stop ->
// watchdog -> damping -> disable. Prints "VMCHECK PASS" or "VMCHECK FAIL: ...".
// No timing assertions (TCG jitter reaches 20 ms): generous timeouts only.
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "pronk/common/cli.hpp"
#include "pronk/hw_bridge/bridge.hpp"
#include "pronk/hw_bridge/calibration.hpp"
#include "pronk/hw_bridge/rt_loop.hpp"
#include "pronk/hw_bridge/socketcan.hpp"

using namespace pronk;
using namespace pronk::hw_bridge;

int main(int argc, char** argv) {
  CLI::App app{
      "End-to-end check of the bridge over real SocketCAN against pronk-can-emulator: "
      "prints VMCHECK PASS or VMCHECK FAIL: ...",
      "pronk-hw-vmcheck"};
  std::string config;
  double rate_Hz = 500.0;
  app.add_option("--config", config, "calibration CALIB.yaml")->required();
  app.add_option("--rate-Hz", rate_Hz, "loop rate [Hz]")
      ->check(cli::inRange(500, 1000))
      ->capture_default_str();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  HardwareSetup setup;
  try {
    setup = loadHardwareSetup(config);
  } catch (const std::exception& e) {
    return cli::report(app, e.what());
  }
  BridgeConfig cfg = setup.bridge;
  cfg.rate_Hz = rate_Hz;
  // Emulated VM timing is coarse: generous timeouts, short ramp.
  cfg.reply_timeout_s = 0.5;
  cfg.watchdog_timeout_s = 0.1;
  cfg.enable_timeout_s = 3.0;
  cfg.ramp_s = 0.2;
  SocketCanTransport::Options opt;
  opt.interfaces = setup.interfaces;
  opt.filters.push_back({0u, kEffFlag | kRtrFlag | kSffMask});  // replies: CAN_MASTER only
  std::string fail;
  try {
    SocketCanTransport transport(opt);
    Bridge bridge(cfg, &transport);
    const auto& stop = installStopSignals();
    const int64_t period = cfg.periodNs();
    enum Phase { kEnable, kCommand, kWatchdog, kDisable, kDone } phase = kEnable;
    int64_t phase_start = -1;
    JointCommand cmd;
    const double kp = 20.0, kd = 0.5, dq = 0.1;
    std::array<double, kNumJoints> target{};
    for (int j = 0; j < kNumJoints; ++j) {
      const int k = j % kJointsPerLeg;
      const double rest = k == kThigh ? kRestThighRad : k == kCalf ? kRestCalfRad : 0.0;
      cmd.q_rad[j] = rest + (k == kThigh ? dq : 0.0);
      cmd.kp_Nm_per_rad[j] = kp;
      cmd.kd_Nms_per_rad[j] = kd;
      // Combined equilibrium with Eq. 30 spring compensation (no load in the emulator).
      const bool spring = cfg.spring.enabled && (k != kHip || cfg.spring.include_hips);
      const double ks = spring ? cfg.spring.kp_Nm_per_rad : 0.0;
      target[j] = (kp * cmd.q_rad[j] + ks * rest) / (kp + ks);
    }
    LoopStats stats;
    runFixedRate(
        period,
        [&](int64_t now, bool stop_req) {
          if (phase_start < 0) {
            phase_start = now;
            bridge.requestEnable();
          }
          if (stop_req && phase != kDisable && phase != kDone) {
            fail = "interrupted";
            bridge.requestDisable();
            phase = kDisable;
          }
          const double t = double(now - phase_start) * 1e-9;
          if (phase == kCommand && t < 1.5) bridge.setJointCommand(cmd, now);
          bridge.tick(now);
          const Diagnostics& d = bridge.diagnostics();
          auto next = [&](Phase p) {
            phase = p;
            phase_start = now;
          };
          switch (phase) {
            case kEnable:
              if (bridge.mode() == BridgeMode::kDamping) {
                std::printf("VMCHECK enable ok after %.3f s\n", t);
                next(kCommand);
              } else if (t > 4.0 || bridge.mode() == BridgeMode::kFault) {
                fail = std::string("enable failed, mode ") + modeName(bridge.mode()) +
                       " faults 0x" + std::to_string(d.faults);
                bridge.requestDisable();
                next(kDisable);
              }
              break;
            case kCommand:
              if (t >= 1.5) {
                int bus_replies[kMaxBuses] = {0, 0, 0, 0};
                for (int j = 0; j < kNumJoints; ++j) {
                  if (d.joints[j].replies > 50) ++bus_replies[cfg.joints[j].bus];
                  const double err = bridge.states().q_rad[j] - target[j];
                  if (std::abs(err) > 0.03) {
                    fail += "joint " + jointNames()[j] + " q " +
                            std::to_string(bridge.states().q_rad[j]) + " target " +
                            std::to_string(target[j]) + "; ";
                  }
                }
                for (int b = 0; b < transport.numBuses(); ++b) {
                  std::printf(
                      "VMCHECK bus %d (%s): joints with replies %d, rx %llu tx %llu enobufs %llu\n",
                      b, setup.interfaces[b].c_str(), bus_replies[b],
                      (unsigned long long)transport.counters(b).rx_frames,
                      (unsigned long long)transport.counters(b).tx_frames,
                      (unsigned long long)transport.counters(b).tx_no_buffer);
                  int expected = 0;
                  for (int j = 0; j < kNumJoints; ++j) expected += cfg.joints[j].bus == b ? 1 : 0;
                  if (bus_replies[b] != expected)
                    fail += "bus " + std::to_string(b) + " missing replies; ";
                }
                if (bridge.mode() != BridgeMode::kRunning) {
                  fail += std::string("mode ") + modeName(bridge.mode()) + " while commanded; ";
                }
                if (fail.empty()) std::printf("VMCHECK command/reply ok, all joints at target\n");
                next(kWatchdog);
              }
              break;
            case kWatchdog:
              if (bridge.mode() == BridgeMode::kDamping && d.watchdog_trips >= 1) {
                std::printf("VMCHECK watchdog -> damping after %.3f s without commands\n", t);
                // Damping command sent: kp 0, kd > 0.
                const auto& mc = bridge.lastMotorCommand(1);
                if (mc.kp_Nm_per_rad != 0.0 || !(mc.kd_Nms_per_rad > 0.0))
                  fail += "damping command wrong; ";
                bridge.requestDisable();
                next(kDisable);
              } else if (t > 2.0) {
                fail += std::string("no watchdog trip, mode ") + modeName(bridge.mode()) + "; ";
                bridge.requestDisable();
                next(kDisable);
              }
              break;
            case kDisable:
              if (bridge.mode() == BridgeMode::kDisabled) {
                std::printf("VMCHECK disable ok after %.3f s\n", t);
                next(kDone);
              } else if (t > 3.0) {
                fail += "disable did not complete; ";
                next(kDone);
              }
              break;
            case kDone:
              return t < 0.1;  // let the FD frames go out and their replies arrive
          }
          return true;
        },
        stop, &stats);
    std::printf("VMCHECK ticks %llu overruns %llu faults 0x%x unknown_frames %llu\n",
                (unsigned long long)stats.ticks, (unsigned long long)stats.overruns,
                bridge.diagnostics().faults,
                (unsigned long long)bridge.diagnostics().unknown_frames);
  } catch (const std::exception& e) {
    fail = std::string("exception: ") + e.what();
  }
  if (fail.empty()) {
    std::printf("VMCHECK PASS\n");
    return 0;
  }
  std::printf("VMCHECK FAIL: %s\n", fail.c_str());
  return 1;
}
