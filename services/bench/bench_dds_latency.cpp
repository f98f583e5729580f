// Joint-state round-trip latency between two processes, pronk's runtime next to Cyclone DDS's own
// `ddsperf` ping/pong in the same run (issue #20; docs/runtime.md, "Latency").
// Size (~575 lines): a benchmark; ping, pong, ddsperf driver and the table are one program.
//
// pronk rows: the ping process publishes JointState on /bench/ping (reliable, keep last 1000;
// --best-effort adds sensor-data rows) stamped with CLOCK_REALTIME; the pong process (this
// executable, forked with --pong) echoes it on /bench/pong with its own stage timestamps in
// effort[0..2]. Both run pronk's loopback-only transports: shared memory, or UDP on 127.0.0.1.
// Per sample the stages are (same host clock):
//   ping stamp -> [write] -> Fast DDS source timestamp -> [transport + RTPS reader] -> reception
//   timestamp (receive thread) -> [hand-off, take, deserialize] -> pong callback -> ... back.
// cyclone rows: `ddsperf pong` and `ddsperf ping RATEHz size BYTES` (UDP on 127.0.0.1, reliable,
// keep last 1, listener mode), when ddsperf is on PATH. ddsperf prints percentiles per 1 s window
// only, so pronk's figures are also given per 1 s window (median over windows, first window
// dropped as warm-up) next to the whole-run percentiles. ratio = cyclone / pronk (>= 1: pronk is
// at least as fast).
// Rows run interleaved (pronk shm, pronk udp, cyclone udp, repeated --repeat times) so that the
// load of this shared machine hits all of them alike; the load average is printed.
//
// Usage: bench_dds_latency [--duration S] [--rate HZ] [--repeat N]
//          [--dispatch executor|inline|both] [--transport shm|udp|both] [--best-effort]
//          [--no-cyclone]
// Run it inside tests/netns_run.sh (private network namespace, loopback only).
#include <dirent.h>
#include <execinfo.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include "pronk/common/cli.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/testing/udp_counters.hpp"

using namespace std::chrono_literals;
using pronk_msgs::msg::JointState;

// Heap allocations of this process (every thread, Fast DDS included), for "allocations per sample".
// BENCH_ALLOC_TRACE=1 prints the call stack of every 64th allocation of the measured window.
static std::atomic<long> g_allocations{0};
static std::atomic<bool> g_trace_allocations{false};
static thread_local bool t_in_trace = false;
void* operator new(std::size_t n) {
  const long k = g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (g_trace_allocations.load(std::memory_order_relaxed) && !t_in_trace && k % 64 == 0) {
    t_in_trace = true;
    void* frames[12];
    const int depth = backtrace(frames, 12);
    std::fprintf(stderr, "--- allocation of %zu B\n", n);
    backtrace_symbols_fd(frames, depth, 2);
    t_in_trace = false;
  }
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

constexpr int kJointStateCdrBytes =
    500;  // 4 encapsulation + 496 (Time, seq, 4x12 f64, 12 u32, 12 f32)

pronk::services::NodeOptions options(bool shm, pronk::services::Dispatch dispatch) {
  pronk::services::NodeOptions o;
  o.context.localhost_only = true;
  o.context.shared_memory = shm;
  o.dispatch = dispatch;
  return o;
}

// Reliable with a 1000-sample history (1 s at 1 kHz): a KEEP_LAST writer drops samples its reader
// has not acknowledged once `depth` newer ones exist, so the history must outlast the longest
// stall of a descheduled peer. 100 samples lost 75-138 of 5000 at load average 17 on the shared
// 2-core VM (stalls up to 240 ms); Qos::Default() keeps only 10.
pronk::services::Qos benchQos(bool best_effort) {
  pronk::services::Qos q = pronk::services::Qos::Default().keepLast(1000);
  if (best_effort) q = pronk::services::Qos::SensorData();
  return q;
}

// Voluntary + involuntary context switches of every thread of process `pid`.
long contextSwitches(pid_t pid) {
  const std::string dir = "/proc/" + std::to_string(pid) + "/task";
  long total = 0;
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return -1;
  while (dirent* e = readdir(d)) {
    if (e->d_name[0] == '.') continue;
    std::ifstream f(dir + "/" + e->d_name + "/status");
    std::string line;
    while (std::getline(f, line)) {
      if (line.rfind("voluntary_ctxt_switches:", 0) == 0 ||
          line.rfind("nonvoluntary_ctxt_switches:", 0) == 0) {
        total += std::atol(line.c_str() + line.find(':') + 1);
      }
    }
  }
  closedir(d);
  return total;
}

// UDP datagrams sent in this network namespace (/proc/net/snmp Udp OutDatagrams): in the private
// namespace of tests/netns_run.sh that is exactly the benchmark's own traffic.
long udpOutDatagrams() { return pronk::testing::udpCounter("OutDatagrams"); }

// CPU time [ns] of every thread of process `pid` (/proc/PID/task/*/schedstat, first field).
long long cpuTimeNs(pid_t pid) {
  const std::string dir = "/proc/" + std::to_string(pid) + "/task";
  long long total = 0;
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return -1;
  while (dirent* e = readdir(d)) {
    if (e->d_name[0] == '.') continue;
    std::ifstream f(dir + "/" + e->d_name + "/schedstat");
    long long ns = 0;
    if (f >> ns) total += ns;
  }
  closedir(d);
  return total;
}

double loadAverage1() {
  std::ifstream f("/proc/loadavg");
  double l = NAN;
  f >> l;
  return l;
}

int runPong(bool shm, bool best_effort, pronk::services::Dispatch dispatch) {
  pronk::services::installSignalHandlers();
  pronk::services::Node node("bench_pong", options(shm, dispatch));
  auto pub = node.createPublisher<JointState>("/bench/pong", benchQos(best_effort));
  JointState r;  // reused: no per-sample construction
  auto sub = node.createSubscriptionWithInfo<JointState>(
      "/bench/ping", benchQos(best_effort),
      [&](const JointState& m, const pronk::services::MessageInfo& info) {
        const int64_t now = pronk::services::nowNs();
        const int64_t stamp = pronk::services::toNs(m.stamp());
        r = m;
        r.effort()[0] = static_cast<double>(info.source_timestamp_ns - stamp);
        r.effort()[1] = static_cast<double>(info.reception_timestamp_ns - info.source_timestamp_ns);
        r.effort()[2] = static_cast<double>(now - info.reception_timestamp_ns);
        pub->publish(r);
      });
  pronk::services::waitForShutdown();
  return 0;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(
      v.size() - 1, static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())) - 1));
  return v[i];
}

double median(std::vector<double> v) { return percentile(std::move(v), 0.5); }

struct Row {
  std::string impl, transport, qos;
  long sent = 0, received = 0;
  double rtt_p50 = NAN, rtt_p99 = NAN, rtt_max = NAN;  // whole run
  double win_p50 = NAN, win_p99 = NAN;                 // median over 1 s windows
  double one_way_p50 = NAN, one_way_p99 = NAN;         // ping stamp -> pong callback
  // Stage medians [us]: write (stamp -> source ts), wire (source -> reception ts), hand-off
  // (reception ts -> callback); ping->pong hop and pong->ping hop.
  double stage[2][3] = {{NAN, NAN, NAN}, {NAN, NAN, NAN}};
  double csw_ping = NAN, csw_pong = NAN, allocs_ping = NAN, udp = NAN;  // per round trip
  double cpu_ping_us = NAN, cpu_pong_us = NAN;                          // CPU time per round trip
  double load = NAN;
  double publish_p50 = NAN;  // duration of Publisher::publish() in the ping's main thread
  bool ok = false;
};

// Median over 1 s windows (first dropped) of the p-th percentile in each window.
double windowed(const std::vector<std::pair<long, double>>& samples, double p) {
  std::map<long, std::vector<double>> by_window;
  for (const auto& [w, v] : samples) by_window[w].push_back(v);
  std::vector<double> per;
  for (auto& [w, v] : by_window) {
    if (w == 0 && by_window.size() > 1) continue;
    per.push_back(percentile(v, p));
  }
  return median(per);
}

Row runPing(const char* self, bool shm, bool best_effort, pronk::services::Dispatch dispatch,
            double duration_s, double rate_hz) {
  Row row;
  row.impl = dispatch == pronk::services::Dispatch::kInline ? "pronk (inline)" : "pronk (executor)";
  row.transport = shm ? "shm" : "udp 127.0.0.1";
  row.qos = best_effort ? "best_effort, keep_last(5)" : "reliable, keep_last(1000)";
  const pid_t pid = fork();
  if (pid == 0) {
    execl(self, self, "--pong", shm ? "shm" : "udp", best_effort ? "be" : "rel",
          dispatch == pronk::services::Dispatch::kInline ? "inline" : "executor",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  {
    pronk::services::Node node("bench_ping", options(shm, dispatch));
    auto pub = node.createPublisher<JointState>("/bench/ping", benchQos(best_effort));
    std::mutex m;
    std::vector<std::pair<long, double>> rtt_us;  // (window, value)
    std::vector<double> one_way_us, st[2][3];
    std::vector<char> seen;
    long warmup_echoes = 0;
    auto sub = node.createSubscriptionWithInfo<JointState>(
        "/bench/pong", benchQos(best_effort),
        [&](const JointState& r, const pronk::services::MessageInfo& info) {
          const int64_t now = pronk::services::nowNs();
          std::lock_guard<std::mutex> lock(m);
          if (r.seq() == 0) ++warmup_echoes;
          if (r.seq() == 0 || r.seq() > seen.size() || seen[r.seq() - 1])
            return;  // warm-up / duplicate
          seen[r.seq() - 1] = 1;
          const double rtt = 1e-3 * static_cast<double>(now - pronk::services::toNs(r.stamp()));
          rtt_us.emplace_back(static_cast<long>(static_cast<double>(r.seq() - 1) / rate_hz), rtt);
          for (int k = 0; k < 3; ++k) st[0][k].push_back(1e-3 * r.effort()[k]);
          const double one_way_ns = r.effort()[0] + r.effort()[1] + r.effort()[2];
          const int64_t pong_cb_ns =
              pronk::services::toNs(r.stamp()) + static_cast<int64_t>(std::llround(one_way_ns));
          one_way_us.push_back(1e-3 * one_way_ns);
          st[1][0].push_back(1e-3 * static_cast<double>(info.source_timestamp_ns - pong_cb_ns));
          st[1][1].push_back(
              1e-3 * static_cast<double>(info.reception_timestamp_ns - info.source_timestamp_ns));
          st[1][2].push_back(1e-3 * static_cast<double>(now - info.reception_timestamp_ns));
        });
    if (!pub->waitForSubscriptions(1, 20s) || !sub->waitForPublishers(1, 20s)) {
      std::fprintf(stderr, "bench: %s: peer not matched\n", row.transport.c_str());
      kill(pid, SIGTERM);
      waitpid(pid, nullptr, 0);
      return row;
    }
    // Warm-up: seq 0 messages (not measured) until 100 came back, at least 200 ms: matching
    // can be satisfied by a stale endpoint of the previous row's pong, so only an echo proves
    // that both directions are up.
    JointState js;
    for (int i = 0;; ++i) {
      js.stamp(pronk::services::now());
      pub->publish(js);
      std::this_thread::sleep_for(1ms);
      std::lock_guard<std::mutex> lock(m);
      if (i >= 200 && warmup_echoes >= 100) break;
      if (i >= 20000) {
        std::fprintf(stderr, "bench: %s: no echo within 20 s\n", row.transport.c_str());
        break;
      }
    }
    const long n = static_cast<long>(duration_s * rate_hz);
    {
      std::lock_guard<std::mutex> lock(m);
      seen.assign(static_cast<std::size_t>(n), 0);
    }
    const long csw0_ping = contextSwitches(getpid()), csw0_pong = contextSwitches(pid);
    const long long cpu0_ping = cpuTimeNs(getpid()), cpu0_pong = cpuTimeNs(pid);
    const long alloc0 = g_allocations.load();
    g_trace_allocations = std::getenv("BENCH_ALLOC_TRACE") != nullptr;
    const long udp0 = udpOutDatagrams();
    const double load0 = loadAverage1();
    const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz));
    std::vector<double> publish_us;
    publish_us.reserve(static_cast<std::size_t>(n));
    auto next = std::chrono::steady_clock::now();
    for (long i = 1; i <= n; ++i) {
      js.seq(static_cast<uint64_t>(i));
      for (int j = 0; j < 12; ++j) js.position()[j] = 1e-3 * static_cast<double>(i + j);
      const int64_t t0 = pronk::services::nowNs();
      js.stamp(pronk::services::toTimeMsg(t0));
      pub->publish(js);
      publish_us.push_back(1e-3 * static_cast<double>(pronk::services::nowNs() - t0));
      ++row.sent;
      next += period;
      std::this_thread::sleep_until(next);
    }
    for (int k = 0; k < 300; ++k) {  // late echoes: up to 3 s
      std::this_thread::sleep_for(10ms);
      std::lock_guard<std::mutex> lock(m);
      if (static_cast<long>(rtt_us.size()) >= n) break;
    }
    const long csw1_ping = contextSwitches(getpid()), csw1_pong = contextSwitches(pid);
    const long long cpu1_ping = cpuTimeNs(getpid()), cpu1_pong = cpuTimeNs(pid);
    const long alloc1 = g_allocations.load();
    g_trace_allocations = false;
    const long udp1 = udpOutDatagrams();
    std::lock_guard<std::mutex> lock(m);
    row.received = static_cast<long>(rtt_us.size());
    std::vector<double> rtt;
    for (const auto& s : rtt_us) rtt.push_back(s.second);
    row.rtt_p50 = percentile(rtt, 0.50);
    row.rtt_p99 = percentile(rtt, 0.99);
    row.rtt_max = rtt.empty() ? NAN : *std::max_element(rtt.begin(), rtt.end());
    row.win_p50 = windowed(rtt_us, 0.50);
    row.win_p99 = windowed(rtt_us, 0.99);
    row.one_way_p50 = percentile(one_way_us, 0.50);
    row.one_way_p99 = percentile(one_way_us, 0.99);
    for (int h = 0; h < 2; ++h)
      for (int k = 0; k < 3; ++k) row.stage[h][k] = median(st[h][k]);
    const double trips = static_cast<double>(std::max(1L, row.received));
    row.csw_ping = static_cast<double>(csw1_ping - csw0_ping) / trips;
    row.csw_pong = static_cast<double>(csw1_pong - csw0_pong) / trips;
    row.allocs_ping = static_cast<double>(alloc1 - alloc0) / trips;
    row.udp = static_cast<double>(udp1 - udp0) / trips;
    row.cpu_ping_us = 1e-3 * static_cast<double>(cpu1_ping - cpu0_ping) / trips;
    row.cpu_pong_us = 1e-3 * static_cast<double>(cpu1_pong - cpu0_pong) / trips;
    row.load = load0;
    row.publish_p50 = percentile(publish_us, 0.5);
    row.ok = row.received > 0;
  }
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  return row;
}

bool onPath(const char* exe) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (!dir.empty() && access((dir + "/" + exe).c_str(), X_OK) == 0) return true;
  }
  return false;
}

// Cyclone DDS's ddsperf ping/pong on UDP 127.0.0.1 (no multicast, peer 127.0.0.1). Parses the
// ping's per-second lines "... size S mean Xus min Xus 50% Xus 90% Xus 99% Xus max Xus cnt N".
Row runCyclone(double duration_s, double rate_hz) {
  Row row;
  row.impl = "cyclone ddsperf";
  row.transport = "udp 127.0.0.1";
  row.qos = "reliable, keep_last(1)";
  const std::string config =
      "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface "
      "address=\"127.0.0.1\" multicast=\"false\"/></Interfaces><AllowMulticast>false"
      "</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
      "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";
  setenv("CYCLONEDDS_URI", config.c_str(), 1);
  const int run_s = static_cast<int>(std::ceil(duration_s)) + 1;  // + 1 s warm-up window
  char pong_cmd[128], ping_cmd[160];
  std::snprintf(pong_cmd, sizeof pong_cmd, "exec ddsperf -D %d pong >/dev/null 2>&1", run_s + 2);
  std::snprintf(ping_cmd, sizeof ping_cmd, "exec ddsperf -D %d ping %.0fHz size %d", run_s, rate_hz,
                kJointStateCdrBytes - 4);
  const pid_t pong = fork();
  if (pong == 0) {
    execl("/bin/sh", "sh", "-c", pong_cmd, static_cast<char*>(nullptr));
    _exit(127);
  }
  const long csw0_pong = contextSwitches(pong);
  const long long cpu0_pong = cpuTimeNs(pong);
  const long udp0 = udpOutDatagrams();
  row.load = loadAverage1();
  int fds[2];
  if (pipe(fds) != 0) return row;
  const pid_t ping = fork();
  if (ping == 0) {
    dup2(fds[1], 1);
    dup2(fds[1], 2);
    close(fds[0]);
    close(fds[1]);
    execl("/bin/sh", "sh", "-c", ping_cmd, static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fds[1]);
  FILE* p = fdopen(fds[0], "r");
  std::vector<double> p50, p99, maxes;
  char line[512];
  long windows = 0;
  while (p != nullptr && std::fgets(line, sizeof line, p) != nullptr) {
    const char* s = std::strstr(line, " size ");
    if (s == nullptr || std::strstr(line, " 50% ") == nullptr) continue;
    double v50 = NAN, v99 = NAN, vmax = NAN;
    long cnt = 0;
    const char* a = std::strstr(line, " 50% ");
    const char* b = std::strstr(line, " 99% ");
    const char* c = std::strstr(line, " max ");
    const char* d = std::strstr(line, " cnt ");
    if (a && b && c && d) {
      v50 = std::atof(a + 5);
      v99 = std::atof(b + 5);
      vmax = std::atof(c + 5);
      cnt = std::atol(d + 5);
    }
    if (windows++ == 0) continue;  // warm-up window
    p50.push_back(v50);
    p99.push_back(v99);
    maxes.push_back(vmax);
    row.received += cnt;
  }
  const long csw1_pong = contextSwitches(pong);
  const long long cpu1_pong = cpuTimeNs(pong);
  if (p != nullptr) fclose(p);
  rusage ru{};
  wait4(ping, nullptr, 0, &ru);  // whole ping run (incl. ~1 s warm-up window and discovery)
  const long udp1 = udpOutDatagrams();
  kill(pong, SIGTERM);
  waitpid(pong, nullptr, 0);
  unsetenv("CYCLONEDDS_URI");
  row.sent = row.received;  // ddsperf sends the next ping when the pong arrived or timed out
  row.win_p50 = median(p50);
  row.win_p99 = median(p99);
  row.rtt_max = maxes.empty() ? NAN : *std::max_element(maxes.begin(), maxes.end());
  if (row.received > 0)
    row.udp = static_cast<double>(udp1 - udp0) / static_cast<double>(row.received);
  if (row.received > 0) {
    const double all = static_cast<double>(row.received) * (1.0 + 1.0 / duration_s);  // + warm-up
    row.csw_ping = static_cast<double>(ru.ru_nvcsw + ru.ru_nivcsw) / all;
    row.cpu_ping_us = (1e6 * static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                       static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec)) /
                      all;
    row.cpu_pong_us = 1e-3 * static_cast<double>(cpu1_pong - cpu0_pong) / all;
  }
  if (csw0_pong >= 0 && csw1_pong >= 0 && row.received > 0)
    row.csw_pong = static_cast<double>(csw1_pong - csw0_pong) / static_cast<double>(row.received);
  row.ok = !p50.empty();
  return row;
}

void printRows(const std::vector<Row>& rows) {
  std::printf(
      "| impl | transport | QoS | sent | recv | loss | RTT p50 | RTT p99 | RTT max | win p50 | win "
      "p99 | 1-way p50 | 1-way p99 | csw/rt ping+pong | allocs/rt ping | UDP dgrams/rt | load1 "
      "|\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    std::printf(
        "| %s | %s | %s | %ld | %ld | %ld | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f "
        "+ %.1f | %.1f + %.1f | %.1f | %.1f | %.2f |\n",
        r.impl.c_str(), r.transport.c_str(), r.qos.c_str(), r.sent, r.received, r.sent - r.received,
        r.rtt_p50, r.rtt_p99, r.rtt_max, r.win_p50, r.win_p99, r.one_way_p50, r.one_way_p99,
        r.csw_ping, r.csw_pong, r.cpu_ping_us, r.cpu_pong_us, r.allocs_ping, r.udp, r.load);
  }
}

}  // namespace

int main(int argc, char** argv) {
  using pronk::services::Dispatch;
  if (argc >= 5 && std::strcmp(argv[1], "--pong") == 0) {
    return runPong(std::strcmp(argv[2], "shm") == 0, std::strcmp(argv[3], "be") == 0,
                   std::strcmp(argv[4], "inline") == 0 ? Dispatch::kInline : Dispatch::kExecutor);
  }
  namespace cli = pronk::cli;
  CLI::App app{
      "Round-trip latency of the 1 kHz joint-state stream between two processes "
      "(pronk runtime; Cyclone's ddsperf beside it when on PATH).",
      "bench_dds_latency"};
  double duration_s = 10.0, rate_hz = 1000.0;
  int repeat = 1;
  bool best_effort = false, no_cyclone = false;
  std::string dispatch = "inline", transport = "both";
  app.add_option("--duration", duration_s, "per row [s]")
      ->check(cli::positiveUpTo(3600))
      ->capture_default_str();
  app.add_option("--rate", rate_hz, "ping rate [Hz]")
      ->check(cli::positiveUpTo(20000))
      ->capture_default_str();
  app.add_option("--repeat", repeat, "runs of the whole table")
      ->check(cli::intRange(1, 100))
      ->capture_default_str();
  app.add_option("--dispatch", dispatch, "subscription dispatch")
      ->check(CLI::IsMember({"executor", "inline", "both"}))
      ->capture_default_str();
  app.add_option("--transport", transport, "Fast DDS transport")
      ->check(CLI::IsMember({"shm", "udp", "both"}))
      ->capture_default_str();
  app.add_flag("--best-effort", best_effort, "also the best-effort rows");
  app.add_flag("--no-cyclone", no_cyclone, "skip the ddsperf rows");
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  bool cyclone = !no_cyclone;
  std::vector<Dispatch> dispatches =
      dispatch == "executor" ? std::vector<Dispatch>{Dispatch::kExecutor}
      : dispatch == "inline" ? std::vector<Dispatch>{Dispatch::kInline}
                             : std::vector<Dispatch>{Dispatch::kExecutor, Dispatch::kInline};
  std::vector<bool> transports = transport == "shm"   ? std::vector<bool>{true}
                                 : transport == "udp" ? std::vector<bool>{false}
                                                      : std::vector<bool>{true, false};
  if (cyclone && !onPath("ddsperf")) {
    std::fprintf(stderr,
                 "bench_dds_latency: ddsperf not on PATH (Debian cyclonedds-tools): "
                 "pronk rows only\n");
    cyclone = false;
  }
  std::vector<Row> rows;
  for (int r = 0; r < repeat; ++r) {
    for (bool shm : transports) {
      for (Dispatch d : dispatches) {
        rows.push_back(runPing(argv[0], shm, false, d, duration_s, rate_hz));
        if (best_effort) rows.push_back(runPing(argv[0], shm, true, d, duration_s, rate_hz));
      }
    }
    if (cyclone) rows.push_back(runCyclone(duration_s, rate_hz));
  }

  std::printf(
      "\nround trip (ping -> pong -> ping) at %.0f Hz, %.1f s per row, %d repetition(s); "
      "pronk JointState %d B CDR, ddsperf KS topic %d B; times in us\n",
      rate_hz, duration_s, repeat, kJointStateCdrBytes, kJointStateCdrBytes - 4);
  printRows(rows);

  std::printf(
      "\nstage medians [us] (pronk rows): write = stamp -> Fast DDS source timestamp, "
      "wire = source -> reception timestamp, hand-off = reception -> user callback; publish() = "
      "duration of the ping's publish call (includes being preempted by the woken receiver)\n");
  std::printf(
      "| impl | transport | ping->pong write | wire | hand-off | pong->ping write | wire "
      "| hand-off | publish() |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    if (r.impl.rfind("pronk", 0) != 0) continue;
    std::printf("| %s | %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f |\n", r.impl.c_str(),
                r.transport.c_str(), r.stage[0][0], r.stage[0][1], r.stage[0][2], r.stage[1][0],
                r.stage[1][1], r.stage[1][2], r.publish_p50);
  }

  // Summary: medians over repetitions of the per-window p50 / p99; ratio = cyclone / pronk.
  std::map<std::string, std::vector<const Row*>> groups;
  for (const Row& r : rows) {
    if (r.qos.rfind("best_effort", 0) == 0) continue;
    groups[r.impl + " | " + r.transport].push_back(&r);
  }
  auto med = [](const std::vector<const Row*>& g, double Row::*f) {
    std::vector<double> v;
    for (const Row* r : g) v.push_back(r->*f);
    return median(v);
  };
  double cy50 = NAN, cy99 = NAN;
  if (groups.count("cyclone ddsperf | udp 127.0.0.1")) {
    cy50 = med(groups["cyclone ddsperf | udp 127.0.0.1"], &Row::win_p50);
    cy99 = med(groups["cyclone ddsperf | udp 127.0.0.1"], &Row::win_p99);
  }
  std::printf("\nsummary (median over %d repetition(s) of the median 1 s-window percentile)\n",
              repeat);
  std::printf(
      "| impl | transport | RTT p50 [us] | RTT p99 [us] | 1-way p99 [us] | ratio p50 "
      "(cyclone/pronk) | ratio p99 |\n|---|---|---|---|---|---|---|\n");
  for (const auto& [name, g] : groups) {
    const double p50 = med(g, &Row::win_p50), p99 = med(g, &Row::win_p99);
    std::printf("| %s | %.1f | %.1f | %.1f | %.2f | %.2f |\n", name.c_str(), p50, p99,
                med(g, &Row::one_way_p99), cy50 / p50, cy99 / p99);
  }

  bool all_ok = true;
  for (const Row& r : rows) {
    all_ok = all_ok && r.ok;
    // Reliable QoS must not lose a sample.
    if (r.impl.rfind("pronk", 0) == 0 && r.qos.rfind("reliable", 0) == 0 && r.received != r.sent)
      all_ok = false;
  }
  return all_ok ? 0 : 1;
}
