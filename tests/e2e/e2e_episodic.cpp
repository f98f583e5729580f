// End-to-end test of episodic learning over DDS (docs/learner.md, "DDS process").
//
//   e2e_episodic --bin DIR --plan FILE --out DIR [--iterations N] [--factor F] [--timeout-s S]
//
// Starts, as separate processes in the current (network) namespace:
//   * the reference source: `pronk-planner --preload elastic` when DIR/pronk-planner exists
//     (the learner then takes the latched /pronk/reference), else the learner gets --plan FILE;
//   * two `pronk-sim-node episode` workers (/pronk/sim/episode, /pronk/sim/episode_1);
//   * `pronk-learner --iterations N --out OUT` (workers: default auto = graph discovery of every
//     /pronk/sim/episode* service; both must be found).
// Subscribes to /pronk/learning_status and /pronk/feedforward and checks: one RUNNING status per
// iteration with a finite MAE, a final CONVERGED status, last-iteration MAE < F x iteration-0 MAE,
// the latched feedforward arrives with the learned weights, weights.json and learning.csv exist,
// the learner exits 0 and every other process exits 0 on SIGTERM. Exit 0 = pass.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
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
namespace StatusC = pronk_msgs::msg::LearningStatus_Constants;

pronk::testing::CheckLog check;

pid_t spawn(const std::vector<std::string>& argv, const std::string& log) {
  const pid_t pid = pronk::testing::spawnProcess(argv, {log, "", false});
  std::printf("started %s (pid %d, log %s)\n", argv[0].c_str(), pid, log.c_str());
  std::fflush(stdout);
  return pid;
}

using pronk::testing::waitExit;

}  // namespace

int main(int argc, char** argv) {
  namespace cli = pronk::cli;
  CLI::App app{
      "End to end: planner (else --plan), two sim episode workers and the episodic "
      "learner as separate processes over DDS.",
      "e2e_episodic"};
  std::string bin, plan, out, config;
  int iterations = 10;
  double factor = 0.7, timeout_s = 80.0;
  app.add_option("--bin", bin, "folder of the pronk executables")->required();
  app.add_option("--plan", plan, "reference plan.json")->required();
  app.add_option("--out", out, "work folder (emptied first)")->required();
  app.add_option("--config", config, "learner config");
  app.add_option("--iterations", iterations, "learning iterations")
      ->check(cli::intRange(1, 10000))
      ->capture_default_str();
  app.add_option("--factor", factor, "learning factor")
      ->check(cli::positive())
      ->capture_default_str();
  app.add_option("--timeout-s", timeout_s, "learner run timeout [s]")
      ->check(cli::positive())
      ->capture_default_str();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  const auto t0 = Clock::now();

  std::mutex mu;
  std::vector<pronk_msgs::msg::LearningStatus> statuses;
  std::vector<pronk_msgs::msg::FeedforwardProfile> profiles;
  pronk::services::Node node("e2e_observer");
  auto sub = node.createSubscription<pronk_msgs::msg::LearningStatus>(
      "/pronk/learning_status", pronk::services::Qos::Default(),
      [&](const pronk_msgs::msg::LearningStatus& m) {
        std::lock_guard<std::mutex> lock(mu);
        statuses.push_back(m);
      });
  auto ff_sub = node.createSubscription<pronk_msgs::msg::FeedforwardProfile>(
      "/pronk/feedforward", pronk::services::Qos::Latched(),
      [&](const pronk_msgs::msg::FeedforwardProfile& m) {
        std::lock_guard<std::mutex> lock(mu);
        profiles.push_back(m);
      });

  std::vector<pid_t> helpers;
  const bool use_planner = std::filesystem::exists(bin + "/pronk-planner");
  std::printf("reference source: %s\n", use_planner
                                            ? "pronk-planner --preload elastic (/pronk/reference)"
                                            : ("--plan " + plan).c_str());
  if (use_planner)
    helpers.push_back(
        spawn({bin + "/pronk-planner", "--preload", "elastic"}, out + "/planner.log"));
  helpers.push_back(spawn({bin + "/pronk-sim-node", "episode", "--service", "/pronk/sim/episode"},
                          out + "/sim0.log"));
  helpers.push_back(spawn({bin + "/pronk-sim-node", "episode", "--service", "/pronk/sim/episode_1"},
                          out + "/sim1.log"));
  // No --workers: the default "auto" discovers every /pronk/sim/episode* service (issue #5).
  std::vector<std::string> largs{bin + "/pronk-learner",
                                 "--iterations",
                                 std::to_string(iterations),
                                 "--out",
                                 out + "/learn",
                                 "--wait-s",
                                 "60",
                                 "--call-timeout-s",
                                 "30"};
  if (!config.empty()) {
    largs.push_back("--config");
    largs.push_back(config);
  }
  if (!use_planner) {
    largs.push_back("--plan");
    largs.push_back(plan);
  }
  const pid_t learner = spawn(largs, out + "/learner.log");
  const int lrc = waitExit(learner, std::chrono::duration<double>(timeout_s));
  check(lrc == 0, "pronk-learner exited with 0 (got " + std::to_string(lrc) + ")");
  std::this_thread::sleep_for(300ms);  // last samples in flight

  for (pid_t p : helpers) kill(p, SIGTERM);
  for (pid_t p : helpers) {
    const int rc = waitExit(p, 15s);
    check(rc == 0, "helper pid " + std::to_string(p) + " exited cleanly on SIGTERM (got " +
                       std::to_string(rc) + ")");
  }

  std::lock_guard<std::mutex> lock(mu);
  std::map<std::uint32_t, double> mae;  // RUNNING status with an iteration result
  const pronk_msgs::msg::LearningStatus* final_status = nullptr;
  for (const auto& s : statuses) {
    if (s.state() == StatusC::STATE_RUNNING && s.message().rfind("iteration ", 0) == 0)
      mae[s.iteration()] = s.mae();
    if (s.state() != StatusC::STATE_RUNNING && s.state() != StatusC::STATE_IDLE) final_status = &s;
  }
  std::printf("received %zu learning_status messages, %zu feedforward profiles\n", statuses.size(),
              profiles.size());
  check(static_cast<int>(mae.size()) == iterations, "one RUNNING status per iteration (" +
                                                        std::to_string(mae.size()) + " of " +
                                                        std::to_string(iterations) + ")");
  bool finite = !mae.empty();
  for (const auto& [it, e] : mae) {
    std::printf("  iteration %u: mae %.5f\n", it, e);
    finite = finite && std::isfinite(e) && e > 0.0;
  }
  check(finite, "every iteration MAE is finite and positive");
  check(final_status && final_status->state() == StatusC::STATE_CONVERGED,
        "final status is CONVERGED (completed): " +
            (final_status ? final_status->message() : std::string("none")));
  if (mae.count(0) && !mae.empty()) {
    const double e0 = mae.at(0), el = mae.rbegin()->second;
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "last-iteration MAE %.5f < %.2f x iteration-0 MAE %.5f (ratio %.3f)", el, factor,
                  e0, el / e0);
    check(el < factor * e0, buf);
  } else {
    check(false, "iteration-0 status received");
  }
  check(!profiles.empty() && final_status && profiles.back().weights() == final_status->weights() &&
            !profiles.back().weights().empty(),
        "latched /pronk/feedforward carries the final weights");
  check(std::filesystem::exists(out + "/learn/weights.json"), "weights.json written");
  // Open-loop baseline (plan torques) reported by the learner.
  double ol_mae = std::nan("");
  std::vector<std::string> workers;
  try {
    std::ifstream sf(out + "/learn/summary.json");
    const nlohmann::json sj = nlohmann::json::parse(sf);
    ol_mae = sj.at("open_loop_mae").get<double>();
    workers = sj.at("workers").get<std::vector<std::string>>();
  } catch (const std::exception& e) {
    std::printf("summary.json: %s\n", e.what());
  }
  check(workers == std::vector<std::string>{"/pronk/sim/episode", "/pronk/sim/episode_1"},
        "--workers auto discovered both episode workers (" + std::to_string(workers.size()) + ")");
  if (!mae.empty()) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "last-iteration MAE %.5f < %.2f x open-loop MAE %.5f (ratio %.3f)",
                  mae.rbegin()->second, factor, ol_mae, mae.rbegin()->second / ol_mae);
    check(std::isfinite(ol_mae) && mae.rbegin()->second < factor * ol_mae, buf);
  }
  // The DDS plant must reproduce the in-process plant (pronk-learn) on the same reference:
  // output times converted exactly from "since touchdown", same H, same iterations.
  if (std::filesystem::exists(bin + "/pronk-learn") &&
      std::filesystem::exists(out + "/learn/reference_plan.json")) {
    std::vector<std::string> cargs{bin + "/pronk-learn",
                                   "--plan",
                                   out + "/learn/reference_plan.json",
                                   "--iterations",
                                   std::to_string(iterations),
                                   "--out",
                                   out + "/cli",
                                   "--no-plots",
                                   "--quiet",
                                   "--workers",
                                   "1"};
    if (!config.empty()) {
      cargs.push_back("--config");
      cargs.push_back(config);
    }
    const int crc = waitExit(spawn(cargs, out + "/cli.log"), 60s);
    std::ifstream f(out + "/cli/learning.csv");
    std::string line;
    std::getline(f, line);
    double max_diff = -1.0;
    int rows = 0;
    while (std::getline(f, line)) {
      const auto c1 = line.find(',');
      const auto c2 = line.find(',', c1 + 1);
      const std::uint32_t it = static_cast<std::uint32_t>(std::stoul(line.substr(0, c1)));
      const double e = std::stod(line.substr(c1 + 1, c2 - c1 - 1));
      if (mae.count(it)) max_diff = std::max(max_diff, std::abs(e - mae.at(it)));
      ++rows;
    }
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "in-process pronk-learn (rc %d, %d rows) gives the same MAE per iteration "
                  "(max |diff| %.3g <= 1e-9)",
                  crc, rows, max_diff);
    check(crc == 0 && rows == iterations && max_diff >= 0.0 && max_diff <= 1e-9, buf);
    // The energy audit (issue 13, docs/energy.md) reaches the DDS learner's summary.json
    // through the Episode replies and is the in-process learner's: same final run.
    auto audit = [](const std::string& file, const char* run, const char* key) {
      try {
        std::ifstream f(file);
        return nlohmann::json::parse(f).at(run).at(key).get<double>();
      } catch (const std::exception& e) {
        std::printf("%s: %s\n", file.c_str(), e.what());
        return std::nan("");
      }
    };
    for (const char* run : {"final_energy_audit", "open_loop_energy_audit"}) {
      const double dds = audit(out + "/learn/summary.json", run, "motor_abs_J");
      const double cli = audit(out + "/cli/summary.json", run, "motor_abs_J");
      const double res = audit(out + "/learn/summary.json", run, "balance_residual_J");
      std::snprintf(buf, sizeof buf,
                    "DDS learner's %s: motor |W| %.6f J = in-process %.6f J, balance residual "
                    "%.4f J <= 2 %%",
                    run, dds, cli, res);
      check(std::isfinite(dds) && dds > 0.0 && std::abs(dds - cli) <= 1e-6 * dds &&
                std::abs(res) <= 0.02 * dds,
            buf);
    }
  }
  {
    std::ifstream f(out + "/learn/learning.csv");
    int lines = 0;
    for (std::string l; std::getline(f, l);) ++lines;
    check(lines == iterations + 1, "learning.csv has a header and one row per iteration");
    std::ifstream h(out + "/learn/learning.csv");
    std::string header;
    std::getline(h, header);
    check(header.find(",motor_abs_stance_J,") != std::string::npos,
          "learning.csv carries the energy audit columns");
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("e2e wall time %.1f s; %s\n", wall, check.failures() == 0 ? "ALL PASSED" : "FAILED");
  return check.failures() == 0 ? 0 : 1;
}
