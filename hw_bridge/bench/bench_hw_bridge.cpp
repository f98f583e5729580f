// bench_hw_bridge: loop timing of the bridge at a fixed rate with 12
// emulated actuators on the in-process virtual bus (real clock), then a
// virtual-time bus-load sweep (1, 2, 4 buses at 500 Hz and 1 kHz).
#include <cstdio>
#include <vector>

#include "pronk/common/cli.hpp"
#include "pronk/hw_bridge/bridge.hpp"
#include "pronk/hw_bridge/emulator.hpp"
#include "pronk/hw_bridge/rt_loop.hpp"
#include "pronk/hw_bridge/virtual_bus.hpp"

using namespace pronk;
using namespace pronk::hw_bridge;

namespace {

std::vector<EmulatedMotorParams> motorsFor(const BridgeConfig& cfg) {
  std::vector<EmulatedMotorParams> motors;
  for (int j = 0; j < kNumJoints; ++j) {
    EmulatedMotorParams p;
    p.motor_id = uint8_t(cfg.joints[j].motor_id);
    p.bus = cfg.joints[j].bus;
    p.model = *can::findBuiltinModel(cfg.joints[j].model);
    const int k = j % kJointsPerLeg;
    p.initial_p_rad = k == kThigh ? kRestThighRad : k == kCalf ? kRestCalfRad : 0.0;
    motors.push_back(p);
  }
  return motors;
}

JointCommand standCommand() {
  JointCommand c;
  for (int j = 0; j < kNumJoints; ++j) {
    const int k = j % kJointsPerLeg;
    c.q_rad[j] = k == kThigh ? kRestThighRad : k == kCalf ? kRestCalfRad : 0.0;
    c.kp_Nm_per_rad[j] = 30.0;
    c.kd_Nms_per_rad[j] = 0.5;
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Bridge loop benchmark on virtual CAN buses: real-clock loop timing, then the "
      "cost of one cycle.",
      "bench_hw_bridge"};
  double duration_s = 5.0, rate = 1000.0;
  int buses = 4, fifo = 0;
  app.add_option("--duration-s", duration_s, "real-clock run [s]")
      ->check(cli::inRange(0.1, 3600))
      ->capture_default_str();
  app.add_option("--rate-Hz", rate, "loop rate [Hz]")
      ->check(cli::inRange(500, 1000))
      ->capture_default_str();
  app.add_option("--buses", buses, "CAN buses")->check(cli::intRange(1, 4))->capture_default_str();
  app.add_option("--fifo", fifo, "SCHED_FIFO priority (0 = none)")
      ->check(cli::intRange(0, 99))
      ->capture_default_str();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;

  // ---- 1. real-clock loop ----
  BridgeConfig cfg = defaultBridgeConfig(buses);
  cfg.rate_Hz = rate;
  cfg.ramp_s = 0.2;
  VirtualCanNetwork::Options nopt;
  nopt.num_buses = buses;
  nopt.bitrate_bps = 1e6;
  nopt.tx_queue_len = 64;
  VirtualCanNetwork net(nopt);
  Bridge bridge(cfg, net.createEndpoint());
  ActuatorEmulator emu(net.createEndpoint(), motorsFor(cfg));
  std::printf("bench_hw_bridge: %d actuators on %d virtual bus(es), %.0f Hz, %.1f s; %s\n",
              kNumJoints, buses, rate, duration_s, setupRealtime(fifo, -1, fifo > 0).c_str());
  const JointCommand cmd = standCommand();
  const int64_t period = cfg.periodNs();
  const std::size_t n_ticks = std::size_t(duration_s * rate) + 10;
  LoopStats stats;
  stats.reserve(n_ticks);
  std::vector<int64_t> tick_cpu;
  tick_cpu.reserve(n_ticks);
  std::atomic<bool> stop{false};
  int64_t t0 = -1;
  bridge.requestEnable();
  runFixedRate(
      period,
      [&](int64_t now, bool) {
        if (t0 < 0) t0 = now;
        net.setTime(now - t0);
        emu.step(now - t0);                     // actuators answer the previous tick's frames
        bridge.setJointCommand(cmd, now - t0);  // fresh command every tick (learner stand-in)
        const int64_t c0 = threadCpuNs();
        bridge.tick(now - t0);
        const int64_t c1 = threadCpuNs();
        if (tick_cpu.size() < tick_cpu.capacity()) tick_cpu.push_back(c1 - c0);
        return now - t0 < int64_t(duration_s * 1e9);
      },
      stop, &stats);
  std::vector<int64_t> jitter;
  jitter.reserve(stats.period_ns.size());
  for (int64_t p : stats.period_ns) jitter.push_back(p > period ? p - period : period - p);
  const Diagnostics& d = bridge.diagnostics();
  std::printf("mode at end: %s, faults 0x%x, replies joint0 %llu, missed %llu\n", modeName(d.mode),
              d.faults, (unsigned long long)d.joints[0].replies,
              (unsigned long long)d.joints[0].missed_replies);
  std::printf("ticks %llu, overruns (periods skipped) %llu\n", (unsigned long long)stats.ticks,
              (unsigned long long)stats.overruns);
  std::printf("period   us: p50 %.1f  p99 %.1f  max %.1f\n", percentile(stats.period_ns, 50) / 1e3,
              percentile(stats.period_ns, 99) / 1e3, percentile(stats.period_ns, 100) / 1e3);
  std::printf("|jitter| us: p50 %.1f  p99 %.1f  max %.1f\n", percentile(jitter, 50) / 1e3,
              percentile(jitter, 99) / 1e3, percentile(jitter, 100) / 1e3);
  std::printf("wake-up late us: p50 %.1f  p99 %.1f  max %.1f\n",
              percentile(stats.wake_late_ns, 50) / 1e3, percentile(stats.wake_late_ns, 99) / 1e3,
              percentile(stats.wake_late_ns, 100) / 1e3);
  std::printf("bridge.tick CPU us: p50 %.2f  p99 %.2f  max %.2f\n", percentile(tick_cpu, 50) / 1e3,
              percentile(tick_cpu, 99) / 1e3, percentile(tick_cpu, 100) / 1e3);
  std::printf("loop body (emulator + bridge) CPU us: p50 %.2f  p99 %.2f  max %.2f\n",
              percentile(stats.cpu_ns, 50) / 1e3, percentile(stats.cpu_ns, 99) / 1e3,
              percentile(stats.cpu_ns, 100) / 1e3);

  // ---- 2. virtual-time bus-load sweep ----
  std::printf(
      "\nbus load, 12 motors, 1 Mbit/s, worst-case stuffing, command (8 B) + reply (8 B) per motor "
      "per tick:\n");
  std::printf("%6s %8s %10s %12s %14s %10s\n", "buses", "rate_Hz", "load_max", "tx_enobufs",
              "missed/joint", "mode");
  for (int nb : {1, 2, 4}) {
    for (double r : {500.0, 1000.0}) {
      BridgeConfig c = defaultBridgeConfig(nb);
      c.rate_Hz = r;
      c.ramp_s = 0.0;
      VirtualCanNetwork::Options o;
      o.num_buses = nb;
      o.tx_queue_len = 10;  // pfifo_fast default of real CAN netdevs
      VirtualCanNetwork vn(o);
      Bridge b(c, vn.createEndpoint());
      ActuatorEmulator e(vn.createEndpoint(), motorsFor(c));
      b.requestEnable();
      const int64_t p = c.periodNs();
      double load = 0;
      for (int64_t k = 0; k < int64_t(r); ++k) {  // 1 s
        const int64_t t = k * p;
        vn.setTime(t);
        e.step(t);
        b.setJointCommand(cmd, t);
        b.tick(t);
        if (k == int64_t(r) / 2)
          for (int bus = 0; bus < nb; ++bus) vn.takeBusLoad(bus);
      }
      vn.setTime(int64_t(r) * p);
      for (int bus = 0; bus < nb; ++bus) load = std::max(load, vn.takeBusLoad(bus));
      uint64_t enobufs = 0, missed = 0;
      for (int bus = 0; bus < nb; ++bus) enobufs += b.diagnostics().buses[bus].tx_no_buffer;
      for (int j = 0; j < kNumJoints; ++j) missed += b.diagnostics().joints[j].missed_replies;
      std::printf("%6d %8.0f %9.0f%% %12llu %14.1f %10s\n", nb, r, 100 * load,
                  (unsigned long long)enobufs, double(missed) / kNumJoints, modeName(b.mode()));
    }
  }
  std::printf(
      "(load counts the wire time of the frames actually sent; a saturated bus drops frames with "
      "ENOBUFS)\n");
  return 0;
}
