// Joint-state latency between two processes at 1 kHz, over shared memory and over loopback UDP
// (both in pronk's loopback-only mode). The ping process publishes JointState on /bench/ping
// (reliable, keep last 100; --best-effort adds sensor-data rows) with a CLOCK_REALTIME stamp; the
// pong process (this executable, forked with --pong) writes (receive time - stamp) into effort[0]
// and echoes on /bench/pong. One-way latency = that difference (same host clock); loss = pings
// never echoed.
//
// Usage: bench_dds_latency [--duration S] [--rate HZ] [--best-effort]
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "pronk/runtime/runtime.hpp"

using namespace std::chrono_literals;
using pronk_msgs::msg::JointState;

namespace {

pronk::rt::NodeOptions options(bool shm) {
  pronk::rt::NodeOptions o;
  o.context.localhost_only = true;
  o.context.shared_memory = shm;
  return o;
}

// Reliable with a 100-sample history (100 ms at 1 kHz), so that a briefly descheduled reader
// does not lose samples to history overwrite (Qos::Default() keeps only 10).
pronk::rt::Qos benchQos(bool best_effort) {
  pronk::rt::Qos q = pronk::rt::Qos::Default().keepLast(100);
  if (best_effort) q = pronk::rt::Qos::SensorData();
  return q;
}

int runPong(bool shm, bool best_effort) {
  pronk::rt::installSignalHandlers();
  pronk::rt::Node node("bench_pong", options(shm));
  auto pub = node.createPublisher<JointState>("/bench/pong", benchQos(best_effort));
  auto sub = node.createSubscriptionWithInfo<JointState>(
      "/bench/ping", benchQos(best_effort),
      [&](const JointState& m, const pronk::rt::MessageInfo&) {
        const int64_t now = pronk::rt::nowNs();
        JointState r = m;
        r.effort()[0] = static_cast<double>(now - pronk::rt::toNs(m.stamp()));
        pub->publish(r);
      });
  pronk::rt::waitForShutdown();
  return 0;
}

struct Row {
  std::string transport, qos;
  long sent = 0, received = 0;
  double p50 = 0, p99 = 0, max = 0, rtt_p50 = 0, rtt_p99 = 0;
  bool ok = false;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(
      v.size() - 1, static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())) - 1));
  return v[i];
}

Row runPing(const char* self, bool shm, bool best_effort, double duration_s, double rate_hz) {
  Row row;
  row.transport = shm ? "shm" : "udp (127.0.0.1)";
  row.qos = best_effort ? "best_effort, keep_last(5)" : "reliable, keep_last(100)";
  const pid_t pid = fork();
  if (pid == 0) {
    execl(self, self, "--pong", shm ? "shm" : "udp", best_effort ? "be" : "rel",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  {
    pronk::rt::Node node("bench_ping", options(shm));
    auto pub = node.createPublisher<JointState>("/bench/ping", benchQos(best_effort));
    std::mutex m;
    std::vector<double> one_way_us, rtt_us;
    std::vector<char> seen;
    auto sub = node.createSubscription<JointState>(
        "/bench/pong", benchQos(best_effort), [&](const JointState& r) {
          const int64_t now = pronk::rt::nowNs();
          std::lock_guard<std::mutex> lock(m);
          if (r.seq() == 0 || r.seq() > seen.size() || seen[r.seq() - 1])
            return;  // warm-up / duplicate
          seen[r.seq() - 1] = 1;
          one_way_us.push_back(r.effort()[0] * 1e-3);
          rtt_us.push_back(1e-3 * static_cast<double>(now - pronk::rt::toNs(r.stamp())));
        });
    if (!pub->waitForSubscriptions(1, 20s) || !sub->waitForPublishers(1, 20s)) {
      std::fprintf(stderr, "bench: %s: peer not matched\n", row.transport.c_str());
      kill(pid, SIGTERM);
      waitpid(pid, nullptr, 0);
      return row;
    }
    // Warm-up: 200 ms of seq 0 messages (ignored), so discovery of both directions settles.
    JointState js;
    for (int i = 0; i < 200; ++i) {
      js.stamp(pronk::rt::now());
      pub->publish(js);
      std::this_thread::sleep_for(1ms);
    }
    const long n = static_cast<long>(duration_s * rate_hz);
    {
      std::lock_guard<std::mutex> lock(m);
      seen.assign(static_cast<std::size_t>(n), 0);
    }
    const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz));
    auto next = std::chrono::steady_clock::now();
    for (long i = 1; i <= n; ++i) {
      js.seq(static_cast<uint64_t>(i));
      for (int j = 0; j < 12; ++j) js.position()[j] = 1e-3 * static_cast<double>(i + j);
      js.stamp(pronk::rt::now());
      pub->publish(js);
      ++row.sent;
      next += period;
      std::this_thread::sleep_until(next);
    }
    std::this_thread::sleep_for(500ms);  // late echoes
    std::lock_guard<std::mutex> lock(m);
    row.received = static_cast<long>(one_way_us.size());
    row.p50 = percentile(one_way_us, 0.50);
    row.p99 = percentile(one_way_us, 0.99);
    row.max = one_way_us.empty() ? NAN : *std::max_element(one_way_us.begin(), one_way_us.end());
    row.rtt_p50 = percentile(rtt_us, 0.50);
    row.rtt_p99 = percentile(rtt_us, 0.99);
    row.ok = row.received > 0;
  }
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 4 && std::strcmp(argv[1], "--pong") == 0) {
    return runPong(std::strcmp(argv[2], "shm") == 0, std::strcmp(argv[3], "be") == 0);
  }
  double duration_s = 10.0, rate_hz = 1000.0;
  bool best_effort = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--duration" && i + 1 < argc) {
      duration_s = std::atof(argv[++i]);
    } else if (a == "--rate" && i + 1 < argc) {
      rate_hz = std::atof(argv[++i]);
    } else if (a == "--best-effort") {
      best_effort = true;
    } else {
      std::fprintf(stderr, "usage: bench_dds_latency [--duration S] [--rate HZ] [--best-effort]\n");
      return 2;
    }
  }
  if (!(duration_s > 0 && duration_s <= 3600) || !(rate_hz > 0 && rate_hz <= 20000)) {
    std::fprintf(stderr, "bench_dds_latency: --duration in (0, 3600], --rate in (0, 20000]\n");
    return 2;
  }
  std::vector<Row> rows;
  for (bool shm : {true, false}) {
    rows.push_back(runPing(argv[0], shm, false, duration_s, rate_hz));
    if (best_effort) rows.push_back(runPing(argv[0], shm, true, duration_s, rate_hz));
  }
  std::printf("\njoint-state latency, %.0f Hz, %.1f s per row, JointState %s\n", rate_hz,
              duration_s, "(12 joints, ~470 B CDR)");
  std::printf(
      "| transport | QoS | sent | received | loss | p50 [us] | p99 [us] | max [us] | RTT p50 [us] "
      "| RTT p99 [us] |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  bool all_ok = true;
  for (const Row& r : rows) {
    std::printf("| %s | %s | %ld | %ld | %ld | %.1f | %.1f | %.1f | %.1f | %.1f |\n",
                r.transport.c_str(), r.qos.c_str(), r.sent, r.received, r.sent - r.received, r.p50,
                r.p99, r.max, r.rtt_p50, r.rtt_p99);
    all_ok = all_ok && r.ok;
  }
  return all_ok ? 0 : 1;
}
