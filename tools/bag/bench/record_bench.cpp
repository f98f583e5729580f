// Recorder throughput (not a test): how many messages per second `pronk-record` keeps up with.
// A generic publisher sends JointState-sized CDR samples (reliable, keep last 1000, as the
// recorder subscribes to reliable publishers) at each offered rate for D seconds; the recorder
// (a child process) writes them into a bag; after its SIGINT the bag's message count is the
// number kept. Loss = sent - recorded. Run it inside tests/netns_run.sh (loopback only).
//
// Usage: pronk_record_bench PRONK_RECORD [--duration S] [RATE_HZ...]   (0 = as fast as possible)
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "pronk/bag/reader.hpp"
#include "pronk/common/cli.hpp"
#include "pronk/services/generic.hpp"
#include "pronk/services/node.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

const std::string kType = "pronk_msgs::msg::dds_::JointState_";

struct Result {
  double offered_hz = 0, sent = 0, recorded = 0, achieved_hz = 0, recorder_cpu_s = 0;
};

Result runOnce(const std::string& recorder, double rate_hz, double duration_s, int index) {
  Result r;
  r.offered_hz = rate_hz;
  const fs::path dir =
      fs::temp_directory_path() /
      ("pronk_record_bench_" + std::to_string(getpid()) + "_" + std::to_string(index));
  fs::remove_all(dir);
  const pid_t pid = fork();
  if (pid == 0) {
    execl(recorder.c_str(), recorder.c_str(), "-o", dir.c_str(), "/bench/record",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  {
    pronk::services::Node node("record_bench");
    pronk::services::GenericPublisher pub(node, "/bench/record", kType,
                                          pronk::services::Qos::Default().keepLast(1000));
    if (!pub.waitForSubscriptions(1, std::chrono::seconds(20))) {
      std::fprintf(stderr, "record_bench: recorder did not subscribe\n");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    std::vector<uint8_t> cdr(500, 0);
    cdr[1] = 0x01;  // CDR little endian
    const long n = rate_hz > 0 ? static_cast<long>(rate_hz * duration_s) : 0;
    const auto t0 = Clock::now();
    const auto end = t0 + std::chrono::duration<double>(duration_s);
    auto next = t0;
    const auto period = rate_hz > 0 ? std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz))
                                    : std::chrono::nanoseconds(0);
    for (long i = 0; rate_hz > 0 ? i < n : Clock::now() < end; ++i) {
      std::memcpy(cdr.data() + 12, &i, sizeof i);  // seq field
      if (pub.publish(cdr)) ++r.sent;
      if (rate_hz > 0) {
        next += period;
        std::this_thread::sleep_until(next);
      }
    }
    r.achieved_hz = r.sent / std::chrono::duration<double>(Clock::now() - t0).count();
    pub.waitForAcknowledgments(std::chrono::seconds(10));
  }
  kill(pid, SIGINT);
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  r.recorder_cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                     1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  try {
    pronk::bag::Reader reader(dir.string());
    r.recorded = static_cast<double>(reader.summary().message_count);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "record_bench: %s\n", e.what());
  }
  fs::remove_all(dir);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = pronk::cli;
  CLI::App app{
      "Recorder throughput: a publisher at each offered rate (0 = as fast as possible) "
      "against PRONK_RECORD.",
      "pronk_record_bench"};
  std::string recorder;
  double duration_s = 3.0;
  std::vector<double> rates;
  app.add_option("PRONK_RECORD", recorder, "the pronk-record executable")->required();
  app.add_option("RATE_HZ", rates, "offered rates (default 1000 5000 20000 0)")
      ->check(cli::inRange(0, 1e7));
  app.add_option("--duration", duration_s, "per rate [s]")
      ->check(cli::positiveUpTo(3600))
      ->capture_default_str();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  if (rates.empty()) rates = {1000, 5000, 20000, 0};
  std::printf(
      "| offered [msg/s] | sent | recorded | loss | publisher achieved [msg/s] | recorded "
      "[msg/s] | recorder CPU [us/msg] |\n|---|---|---|---|---|---|---|\n");
  int k = 0;
  for (double rate : rates) {
    const Result r = runOnce(recorder, rate, duration_s, k++);
    std::printf("| %s | %.0f | %.0f | %.0f | %.0f | %.0f | %.1f |\n",
                rate > 0 ? std::to_string(static_cast<long>(rate)).c_str() : "max", r.sent,
                r.recorded, r.sent - r.recorded, r.achieved_hz, r.recorded / duration_s,
                r.recorded > 0 ? 1e6 * r.recorder_cpu_s / r.recorded : 0.0);
  }
  return 0;
}
