// Production loop driver: a fixed-rate loop on CLOCK_MONOTONIC with
// clock_nanosleep(TIMER_ABSTIME), optional SCHED_FIFO / CPU pinning /
// mlockall, per-tick period and CPU-time recording into preallocated
// buffers, and SIGINT/SIGTERM -> a stop flag (orderly disable by the caller).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace pronk::hw_bridge {

int64_t monotonicNs();
int64_t threadCpuNs();

struct LoopStats {
  std::vector<int64_t> period_ns;     ///< reserved by the caller; recording stops when full
  std::vector<int64_t> cpu_ns;        ///< CPU time of body() per tick
  std::vector<int64_t> wake_late_ns;  ///< wake-up time minus the scheduled time
  uint64_t ticks = 0;
  uint64_t overruns = 0;  ///< ticks that started more than one period late (periods skipped)
  void reserve(std::size_t n) {
    period_ns.reserve(n);
    cpu_ns.reserve(n);
    wake_late_ns.reserve(n);
  }
};

/// Calls body(now_ns) every period_ns until it returns false or `stop` is set
/// (in which case body keeps being called until it returns false, so the
/// caller can run an orderly disable). Never allocates while running when the
/// stats buffers are reserved.
void runFixedRate(int64_t period_ns,
                  const std::function<bool(int64_t now_ns, bool stop_requested)>& body,
                  const std::atomic<bool>& stop, LoopStats* stats);

/// Best-effort real-time setup; returns a description of what worked / failed.
std::string setupRealtime(int fifo_priority, int cpu, bool lock_memory);

/// Installs SIGINT/SIGTERM handlers that set the returned flag.
const std::atomic<bool>& installStopSignals();

/// Percentile (0..100) of a copy of v (sorted); 0 when empty.
int64_t percentile(std::vector<int64_t> v, double pct);

}  // namespace pronk::hw_bridge
