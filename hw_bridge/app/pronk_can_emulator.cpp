// pronk-can-emulator: emulated MIT-protocol actuators on SocketCAN buses,
// one per joint of a bridge calibration file (same bus / motor id / model).
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "pronk/common/cli.hpp"
#include "pronk/common/config.hpp"
#include "pronk/hw_bridge/calibration.hpp"
#include "pronk/hw_bridge/emulator.hpp"
#include "pronk/hw_bridge/rt_loop.hpp"
#include "pronk/hw_bridge/socketcan.hpp"

using namespace pronk;
using namespace pronk::hw_bridge;

int main(int argc, char** argv) {
  CLI::App app{
      "Emulates every actuator of the calibration file on its SocketCAN bus until "
      "SIGINT/SIGTERM or the duration elapses (0 = forever), then prints EMU_SUMMARY.",
      "pronk-can-emulator"};
  std::string config;
  double duration_s = 0.0, substep_us = 25.0;
  int dlc = 8;
  app.add_option("--config", config, "calibration CALIB.yaml")->required();
  app.add_option("--duration-s", duration_s, "run time, 0 = until a signal [s]")
      ->check(cli::inRange(0.0, 1e6))
      ->capture_default_str();
  app.add_option("--reply-dlc", dlc, "reply frame length [bytes]")
      ->check(cli::intRange(6, 8))
      ->capture_default_str();
  app.add_option("--substep-us", substep_us, "emulated motor dynamics step [us]")
      ->check(cli::inRange(5, 500))
      ->capture_default_str();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  const int64_t substep_ns = int64_t(substep_us * 1000);
  HardwareSetup setup;
  try {
    setup = loadHardwareSetup(config);
  } catch (const std::exception& e) {
    return cli::report(app, e.what());
  }
  std::vector<EmulatedMotorParams> motors;
  SocketCanTransport::Options opt;
  opt.interfaces = setup.interfaces;
  for (int j = 0; j < kNumJoints; ++j) {
    const JointCalibration& c = setup.bridge.joints[j];
    EmulatedMotorParams p;
    p.motor_id = uint8_t(c.motor_id);
    p.bus = c.bus;
    for (const auto& m : setup.bridge.models) {
      if (m.name == c.model) p.model = m;
    }
    const double q_rest = j % kJointsPerLeg == kThigh  ? kRestThighRad
                          : j % kJointsPerLeg == kCalf ? kRestCalfRad
                                                       : 0.0;
    p.initial_p_rad = c.zero_offset_rad + c.direction * c.gear_ratio * q_rest;
    p.reply_dlc = dlc;
    motors.push_back(p);
    opt.filters.push_back({uint32_t(c.motor_id), kEffFlag | kRtrFlag | kSffMask});
  }
  try {
    SocketCanTransport transport(opt);
    ActuatorEmulator emu(&transport, motors, substep_ns);
    const auto& stop = installStopSignals();
    const int64_t t0 = monotonicNs();
    std::printf("EMU_READY motors=%zu buses=%zu\n", motors.size(), setup.interfaces.size());
    std::fflush(stdout);
    while (!stop.load()) {
      const int64_t now = monotonicNs();
      if (duration_s > 0 && now - t0 > int64_t(duration_s * 1e9)) break;
      emu.step(now);
      transport.waitReadable(2000000);  // frames (drained by step) or 2 ms
    }
    // Handle what is still queued (e.g. the exit-motor-mode frames) before reporting.
    for (int k = 0; k < 20; ++k) {
      emu.step(monotonicNs());
      if (!transport.waitReadable(10000000)) break;
    }
    uint64_t enters = 0, exits = 0, commands = 0, replies = 0;
    int in_mode = 0;
    for (int i = 0; i < emu.numMotors(); ++i) {
      const auto& s = emu.state(i);
      enters += s.enters;
      exits += s.exits;
      commands += s.commands;
      replies += s.replies;
      in_mode += s.motor_mode ? 1 : 0;
      bool all_enter_exit = s.enters > 0 && s.exits > 0;
      if (!all_enter_exit)
        std::printf("EMU motor bus=%d id=%d enters=%llu exits=%llu\n", emu.params(i).bus,
                    emu.params(i).motor_id, (unsigned long long)s.enters,
                    (unsigned long long)s.exits);
    }
    int motors_cycled = 0;
    for (int i = 0; i < emu.numMotors(); ++i) {
      if (emu.state(i).enters > 0 && emu.state(i).exits > 0 && emu.state(i).commands > 0)
        ++motors_cycled;
    }
    std::printf(
        "EMU_SUMMARY motors=%d enters=%llu exits=%llu commands=%llu replies=%llu in_motor_mode=%d "
        "cycled=%d all_disabled=%d\n",
        emu.numMotors(), (unsigned long long)enters, (unsigned long long)exits,
        (unsigned long long)commands, (unsigned long long)replies, in_mode, motors_cycled,
        (in_mode == 0 && motors_cycled == emu.numMotors()) ? 1 : 0);
    std::fflush(stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
