#include "pronk/hw_bridge/rt_loop.hpp"

#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>

namespace pronk::hw_bridge {
namespace {

std::atomic<bool> g_stop{false};

void onSignal(int) { g_stop.store(true); }

timespec toTimespec(int64_t ns) {
  timespec ts;
  ts.tv_sec = time_t(ns / 1000000000LL);
  ts.tv_nsec = long(ns % 1000000000LL);
  return ts;
}

}  // namespace

int64_t monotonicNs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

int64_t threadCpuNs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return int64_t(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void runFixedRate(int64_t period_ns, const std::function<bool(int64_t, bool)>& body,
                  const std::atomic<bool>& stop, LoopStats* stats) {
  int64_t next = monotonicNs() + period_ns;
  int64_t prev_start = -1;
  for (;;) {
    const timespec ts = toTimespec(next);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    const int64_t start = monotonicNs();
    const int64_t cpu0 = threadCpuNs();
    const bool keep = body(start, stop.load());
    const int64_t cpu1 = threadCpuNs();
    if (stats) {
      ++stats->ticks;
      if (prev_start >= 0 && stats->period_ns.size() < stats->period_ns.capacity()) {
        stats->period_ns.push_back(start - prev_start);
        stats->cpu_ns.push_back(cpu1 - cpu0);
        stats->wake_late_ns.push_back(start - next);
      }
    }
    prev_start = start;
    if (!keep) return;
    next += period_ns;
    const int64_t now = monotonicNs();
    if (now > next) {  // overrun: skip the missed periods, keep the phase
      const int64_t missed = (now - next) / period_ns + 1;
      next += missed * period_ns;
      if (stats) stats->overruns += uint64_t(missed);
    }
  }
}

std::string setupRealtime(int fifo_priority, int cpu, bool lock_memory) {
  std::string msg;
  if (lock_memory) {
    msg += mlockall(MCL_CURRENT | MCL_FUTURE) == 0
               ? "mlockall ok; "
               : std::string("mlockall failed: ") + strerror(errno) + "; ";
  }
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    const int r = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    msg += r == 0 ? "pinned to cpu " + std::to_string(cpu) + "; "
                  : std::string("affinity failed: ") + strerror(r) + "; ";
  }
  if (fifo_priority > 0) {
    sched_param sp{};
    sp.sched_priority = fifo_priority;
    const int r = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    msg += r == 0 ? "SCHED_FIFO " + std::to_string(fifo_priority) + "; "
                  : std::string("SCHED_FIFO failed: ") + strerror(r) + "; ";
  }
  return msg.empty() ? "default scheduling" : msg;
}

const std::atomic<bool>& installStopSignals() {
  struct sigaction sa;
  memset(&sa, 0, sizeof(sa));
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return g_stop;
}

int64_t percentile(std::vector<int64_t> v, double pct) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = pct / 100.0 * double(v.size() - 1);
  return v[std::size_t(pos + 0.5)];
}

}  // namespace pronk::hw_bridge
