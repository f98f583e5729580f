// End-to-end test of worker loss in episodic learning over DDS (docs/learner.md, "Failures").
//
//   e2e_worker_loss --bin DIR --plan FILE --config FILE --sim-config FILE --out DIR [--iterations
//   N]
//
// Two `pronk-sim-node episode` workers (/pronk/sim/episode, /pronk/sim/episode_1) and
// `pronk-learner --workers <both>`, as separate processes in the current (network) namespace:
//   run A: no loss (the reference result);
//   run B: worker 1 is killed with SIGKILL while H is being identified (episodes in flight on
//          both workers), then restarted under the same name.
// Checks: both runs exit 0; run B's summary.json records worker 1 "lost" within 10 s of the kill
// (CLOCK_MONOTONIC on both sides; the figure is printed: ~1.0 s idle with the workers' 1 s lease,
// 2.8 s once under ctest -j2 load, so the bound only catches a detection that falls back to the
// 30 s call timeout, not the <= 2 s target, which is a measurement, not a timed test), at least one
// episode re-dispatched, worker 1 "rejoined" and live again at the end; run B's per-iteration MAE
// and final weights are bit-identical to run A. Exit 0 = pass.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "pronk/common/cli.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/testing/child_process.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

pronk::testing::CheckLog check;

pid_t spawn(const std::vector<std::string>& argv, const std::string& log) {
  const pid_t pid = pronk::testing::spawnProcess(argv, {log, "", false});
  std::printf("started %s (pid %d, log %s)\n", argv[0].c_str(), pid, log.c_str());
  std::fflush(stdout);
  return pid;
}

/// The MAE column of learning.csv as text (exact comparison).
std::vector<std::string> maeColumn(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> out;
  std::string line;
  std::getline(f, line);
  while (std::getline(f, line)) {
    const auto c1 = line.find(',');
    const auto c2 = line.find(',', c1 + 1);
    out.push_back(line.substr(c1 + 1, c2 - c1 - 1));
  }
  return out;
}

nlohmann::json readJson(const std::string& path) {
  try {
    std::ifstream f(path);
    return nlohmann::json::parse(f);
  } catch (const std::exception& e) {
    std::printf("%s: %s\n", path.c_str(), e.what());
    return nlohmann::json::object();
  }
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = pronk::cli;
  CLI::App app{
      "End to end: the episodic learner keeps learning when one of two sim episode "
      "workers is killed.",
      "e2e_worker_loss"};
  std::string bin, plan, config, out, sim_config;
  int iterations = 40;  // ctest: 500, so run B outlasts the restarted worker's start-up
  app.add_option("--bin", bin, "folder of the pronk executables")->required();
  app.add_option("--plan", plan, "reference plan.json")->required();
  app.add_option("--config", config, "learner config")->required();
  app.add_option("--sim-config", sim_config, "plant config of the workers")->required();
  app.add_option("--out", out, "work folder (emptied first)")->required();
  app.add_option("--iterations", iterations, "learning iterations")
      ->check(cli::intRange(1, 10000))
      ->capture_default_str();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  const std::string w0 = "/pronk/sim/episode", w1 = "/pronk/sim/episode_1";
  auto worker = [&](const std::string& name, const std::string& log) {
    // The precise plant (~5x the default cost) keeps run B going well past the restarted worker's
    // start-up and discovery, so its rejoin happens inside the run on a fast or a loaded machine.
    return spawn({bin + "/pronk-sim-node", "episode", "--service", name, "--config", sim_config},
                 out + "/" + log);
  };
  auto learner = [&](const std::string& dir) {
    return spawn({bin + "/pronk-learner", "--plan", plan, "--config", config, "--iterations",
                  std::to_string(iterations), "--out", out + "/" + dir, "--workers", w0 + "," + w1,
                  "--wait-s", "60", "--call-timeout-s", "60",
                  // all --iterations run (no divergence stop on the slow late creep), so run B
                  // lasts long enough for the restarted worker to start and rejoin
                  "--set", "filc.divergence_iterations=1000000"},
                 out + "/" + dir + ".log");
  };

  std::atomic<bool> identifying{false};
  pronk::services::Node node("e2e_worker_loss");
  auto sub = node.createSubscription<pronk_msgs::msg::LearningStatus>(
      "/pronk/learning_status", pronk::services::Qos::Default(),
      [&](const pronk_msgs::msg::LearningStatus& m) {
        if (m.message().rfind("identifying H", 0) == 0) identifying = true;
      });

  pid_t p0 = worker(w0, "sim0.log");
  pid_t p1 = worker(w1, "sim1.log");

  // Run A: no loss.
  const int rc_a = pronk::testing::waitExit(learner("a"), 120s);
  check(rc_a == 0, "run A (no loss) exited with 0 (got " + std::to_string(rc_a) + ")");

  // Run B: kill worker 1 during the H identification, restart it.
  identifying = false;
  const pid_t lb = learner("b");
  const auto wait_deadline = Clock::now() + 90s;
  // The learner's own log line comes without a DDS delivery: under load the status sample can
  // arrive after the identification (and the whole run) is over, and the kill would miss it.
  auto logSaysIdentifying = [&] {
    std::ifstream log(out + "/b.log");
    std::string line;
    while (std::getline(log, line))
      if (line.find("identifying H") != std::string::npos) return true;
    return false;
  };
  while (!identifying && !logSaysIdentifying() && Clock::now() < wait_deadline)
    std::this_thread::sleep_for(5ms);
  if (logSaysIdentifying()) identifying = true;
  check(identifying.load(), "run B reached the H identification");
  std::this_thread::sleep_for(100ms);  // both workers busy
  kill(p1, SIGKILL);
  const double t_kill = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
  waitpid(p1, nullptr, 0);
  std::printf("killed worker 1 (pid %d) with SIGKILL\n", p1);
  std::this_thread::sleep_for(1500ms);
  p1 = worker(w1, "sim1_restarted.log");
  const int rc_b = pronk::testing::waitExit(lb, 180s);
  check(rc_b == 0, "run B (worker 1 killed) exited with 0 (got " + std::to_string(rc_b) + ")");

  for (pid_t p : {p0, p1}) kill(p, SIGTERM);
  for (pid_t p : {p0, p1}) pronk::testing::waitExit(p, 15s);

  const nlohmann::json sa = readJson(out + "/a/summary.json");
  const nlohmann::json sb = readJson(out + "/b/summary.json");
  double detect_s = -1.0;
  bool rejoined = false;
  if (sb.contains("worker_events")) {
    for (const auto& e : sb["worker_events"]) {
      if (e.value("worker", "") != w1) continue;
      if (e.value("event", "") == "lost" && detect_s < 0.0)
        detect_s = e.value("t_monotonic_s", 0.0) - t_kill;
      if (e.value("event", "") == "rejoined") rejoined = true;
    }
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, "worker 1 reported lost %.3f s after the kill (<= 10 s)",
                detect_s);
  check(detect_s >= 0.0 && detect_s <= 10.0, buf);
  const long redispatched = sb.value("episodes_redispatched", 0L);
  check(redispatched >= 1,
        "the in-flight episode was re-dispatched (" + std::to_string(redispatched) + ")");
  check(rejoined, "the restarted worker 1 rejoined");
  check(sb.value("workers", std::vector<std::string>{}) == std::vector<std::string>{w0, w1},
        "summary.json lists both workers live at the end");
  check(sa.value("worker_events", nlohmann::json::array()).empty(), "run A has no worker events");
  const auto ma = maeColumn(out + "/a/learning.csv"), mb = maeColumn(out + "/b/learning.csv");
  check(static_cast<int>(ma.size()) == iterations && ma == mb,
        "per-iteration MAE identical to the run without the loss (" + std::to_string(ma.size()) +
            " / " + std::to_string(mb.size()) + " rows)");
  const nlohmann::json wa = readJson(out + "/a/weights.json");
  const nlohmann::json wb = readJson(out + "/b/weights.json");
  check(wa.contains("weights_Nms") && wa["weights_Nms"] == wb["weights_Nms"],
        "final weights bit-identical to the run without the loss");
  const nlohmann::json ha = readJson(out + "/a/H.json");
  const nlohmann::json hb = readJson(out + "/b/H.json");
  check(ha.contains("H") && ha["H"] == hb["H"] && ha["d"] == hb["d"],
        "identified H and d bit-identical to the run without the loss");
  std::printf("%s\n", check.failures() == 0 ? "ALL PASSED" : "FAILED");
  return check.failures() == 0 ? 0 : 1;
}
