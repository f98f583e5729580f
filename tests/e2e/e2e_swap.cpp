// Swap test (issue #6): continuous learning through the streaming topics, once against
// `pronk-sim-node realtime` and once against `pronk-hw-bridge --backend sim`, with the
// committed launch files learner/launch/continuous_{sim,hw}.yaml (docs/learner.md, "DDS process").
// Size (~520 lines): one end-to-end scenario, its checks read top to bottom.
//
//   e2e_swap --bin DIR --src DIR --work DIR [--strides N] [--stride-timeout-s S]
//
// 1. The two launch files must differ in exactly one line, the plant line.
// 2. H is identified in process: `pronk-learn --continuous --iterations N` on the plan the launch
//    files name (also the in-process reference run for the comparison).
// 3. Per backend: a working directory that looks like the repository root (symlinks planner, sim,
//    hw_bridge, out/continuous_h/H.json) and `pronk-launch <launch file>` in it. The driver
//    follows /pronk/learning_status, /pronk/stride_result and /pronk/feedforward; after N
//    strides (or when the learner ends by itself) it sends SIGTERM to pronk-launch.
// Checks per backend: one RUNNING status per stride with a finite MAE, a profile published per
// stride, strides ended at a detected apex (i.e. the profiles were executed: a robot that got no
// push-off never leaves the ground), weights.json / weights_best.json / strides.csv /
// summary.json written, pronk-launch stops everything on SIGTERM within the grace period
// (exit 143, nothing killed) with status "interrupted"; no fall within the first strides; and
// across backends and the in-process run: the first-stride and the mean MAE within a
// tolerance. Prints every figure. Exit 0 = pass.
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
#include <set>
#include <sstream>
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
// Take-offs needed in the strides. A robot that gets no profile stands passively: it never takes
// off; one that executes the profiles hops. How far and in which direction it moves in 24 strides
// from standstill is chaotic on ego_real (a rounding-only change of the dynamics turned +0.18 m
// in process into +0.08 m, and the bridge's run into -0.06 m; sim node take-offs 20-24 of 24
// became 8), so the check asks for take-offs, not for a distance (hopping in place nets ~0 m:
// -0.006 m in one bridge run with 6 take-offs) or a count that the last bits decide. Measured after
// that change: 6-8 take-offs of 24 on either backend; 0 without profiles.
constexpr int kMinTakeoffs = 3;
namespace fs = std::filesystem;
namespace StatusC = pronk_msgs::msg::LearningStatus_Constants;

pronk::testing::CheckLog check;

// Own process group: a test timeout never signals the driver.
pid_t spawn(const std::vector<std::string>& argv, const std::string& log, const std::string& cwd) {
  const pid_t pid = pronk::testing::spawnProcess(argv, {log, cwd, true});
  std::printf("started %s (pid %d, log %s)\n", argv[0].c_str(), pid, log.c_str());
  std::fflush(stdout);
  return pid;
}

using pronk::testing::waitExit;

/// True while pid runs; once it has ended, *code gets its exit code (128 + signal).
bool running(pid_t pid, int* code) {
  int st = 0;
  if (waitpid(pid, &st, WNOHANG) != pid) return true;
  *code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return false;
}

std::vector<std::string> lines(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(f, l);) out.push_back(l);
  return out;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// strides.csv -> rows of named columns.
std::vector<std::map<std::string, std::string>> readCsv(const std::string& path) {
  std::vector<std::map<std::string, std::string>> rows;
  const auto ls = lines(path);
  if (ls.empty()) return rows;
  auto split = [](const std::string& l) {
    std::vector<std::string> v;
    std::stringstream ss(l);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(c);
    return v;
  };
  const auto head = split(ls[0]);
  for (std::size_t i = 1; i < ls.size(); ++i) {
    const auto c = split(ls[i]);
    std::map<std::string, std::string> r;
    for (std::size_t k = 0; k < head.size() && k < c.size(); ++k) r[head[k]] = c[k];
    rows.push_back(r);
  }
  return rows;
}

double num(const std::map<std::string, std::string>& r, const std::string& k) {
  const auto it = r.find(k);
  if (it == r.end()) return std::nan("");
  try {
    return std::stod(it->second);
  } catch (...) {
    return std::nan("");
  }
}

struct RunFigures {
  std::string name;
  std::vector<double> mae, dist;
  std::vector<int> apex, flight;
  long plant_profiles = -1;  ///< profiles the plant itself reports as started / accepted
  int statuses = 0, profiles = 0, results = 0, launch_exit = -2;
  bool fell = false;
  int fall_stride = -1;
  std::string status;
  double wall_s = 0.0;
};

void printFigures(const RunFigures& f) {
  std::printf("figures %-9s strides %zu, falls %s, status %s, wall %.1f s\n", f.name.c_str(),
              f.mae.size(), f.fell ? ("at stride " + std::to_string(f.fall_stride)).c_str() : "0",
              f.status.c_str(), f.wall_s);
  for (std::size_t i = 0; i < f.mae.size(); ++i)
    std::printf("  %-9s stride %2zu  mae %.4f  distance %+.3f m%s\n", f.name.c_str(), i, f.mae[i],
                f.dist[i], i < f.apex.size() && !f.apex[i] ? "  (no apex)" : "");
  std::fflush(stdout);
}

struct Args {
  std::string bin, src, work;
  int strides = 12;
  double stride_timeout_s = 20.0;
};

}  // namespace

int main(int argc, char** argv) {
  namespace cli = pronk::cli;
  CLI::App app{
      "End to end: the continuous learner swapped between the sim and the bridge "
      "plant by launch file.",
      "e2e_swap"};
  Args a;
  app.add_option("--bin", a.bin, "folder of the pronk executables")->required();
  app.add_option("--src", a.src, "source tree (launch files, configs)")->required();
  app.add_option("--work", a.work, "work folder (emptied first)")->required();
  app.add_option("--strides", a.strides, "strides per plant")
      ->check(cli::intRange(2, 100000))
      ->capture_default_str();
  app.add_option("--stride-timeout-s", a.stride_timeout_s, "wait per stride [s]")
      ->check(cli::positive())
      ->capture_default_str();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  const auto t_all = Clock::now();
  fs::remove_all(a.work);
  fs::create_directories(a.work);
  const std::string sim_launch = a.src + "/learner/launch/continuous_sim.yaml";
  const std::string hw_launch = a.src + "/learner/launch/continuous_hw.yaml";

  // 1. The launch files differ in the plant line only.
  {
    const auto ls = lines(sim_launch), lh = lines(hw_launch);
    int diffs = 0;
    std::string dsim, dhw;
    for (std::size_t i = 0; i < std::max(ls.size(), lh.size()); ++i) {
      const std::string x = i < ls.size() ? ls[i] : "", y = i < lh.size() ? lh[i] : "";
      if (x != y) {
        ++diffs;
        dsim = x;
        dhw = y;
      }
    }
    check(!ls.empty() && ls.size() == lh.size() && diffs == 1,
          "launch files differ in exactly one line (" + std::to_string(diffs) + ")");
    check(dsim.find("name: plant") != std::string::npos &&
              dsim.find("pronk-sim-node") != std::string::npos &&
              dhw.find("name: plant") != std::string::npos &&
              dhw.find("pronk-hw-bridge") != std::string::npos,
          "the differing line is the plant (pronk-sim-node vs pronk-hw-bridge)");
  }

  // 1b. The plants' config is the learner config's plant with its output point: the learner
  // config names sim_config and output_point, learner/launch/ego_real_com.yaml must be that sim
  // config (same non-comment lines) plus `outputs: point: <output_point>`.
  {
    auto value = [&](const std::string& file, const std::string& key) {
      for (const auto& l : lines(file)) {
        const auto k = l.find(key + ":");
        if (k == std::string::npos || l.find('#') < k) continue;
        std::string v = l.substr(k + key.size() + 1);
        v = v.substr(0, v.find('#'));
        v.erase(0, v.find_first_not_of(' '));
        v.erase(v.find_last_not_of(' ') + 1);
        return v;
      }
      return std::string();
    };
    auto content = [&](const std::string& file) {  // non-comment lines, outputs block removed
      std::vector<std::string> out;
      bool in_outputs = false;
      for (auto l : lines(file)) {
        const auto h = l.find('#');
        if (h != std::string::npos) l = l.substr(0, h);
        l.erase(l.find_last_not_of(' ') + 1);
        if (l.empty()) continue;
        if (l[0] != ' ') in_outputs = l.rfind("outputs:", 0) == 0;
        if (!in_outputs) out.push_back(l);
      }
      return out;
    };
    const std::string lcfg = a.src + "/learner/config/continuous.yaml";
    const std::string plant_cfg = a.src + "/learner/launch/ego_real_com.yaml";
    const std::string sim_cfg = value(lcfg, "sim_config");
    const std::string point = value(lcfg, "output_point");
    check(!sim_cfg.empty() && content(a.src + "/" + sim_cfg) == content(plant_cfg),
          "learner/launch/ego_real_com.yaml is the physics of continuous.yaml's sim_config (" +
              sim_cfg + ")");
    check(value(plant_cfg, "point") == (point.empty() ? "trunk_origin" : point),
          "the plants report continuous.yaml's output_point (" + point + ")");
  }

  // 2. H identified in process on the plan of the launch file (+ the in-process reference run).
  const std::string plan = a.src + "/planner/examples/elastic_plan.json";
  const std::string hdir = a.work + "/inprocess";
  RunFigures inproc;
  inproc.name = "inprocess";
  {
    const auto t0 = Clock::now();
    const pid_t p = spawn({a.bin + "/pronk-learn", "--continuous", "--plan", plan, "--iterations",
                           std::to_string(a.strides), "--no-plots", "--quiet", "--out", hdir},
                          a.work + "/pronk_learn.log", "");
    const int rc = waitExit(p, 300s);
    inproc.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    check(rc == 0, "pronk-learn --continuous ran and succeeded (exit " + std::to_string(rc) + ")");
    check(fs::exists(hdir + "/H.json"), "H.json identified in process");
    for (const auto& r : readCsv(hdir + "/strides.csv")) {
      if (r.at("plant_status") != "ok") {
        inproc.fell = true;
        inproc.fall_stride = static_cast<int>(inproc.mae.size());
        break;
      }
      inproc.mae.push_back(num(r, "mae"));
      inproc.dist.push_back(num(r, "distance_m"));
      inproc.apex.push_back(1);
    }
    printFigures(inproc);
    check(!inproc.fell && static_cast<int>(inproc.mae.size()) == a.strides,
          "in process: every stride completed without a fall (" +
              std::to_string(inproc.mae.size()) + " of " + std::to_string(a.strides) + ")");
  }

  std::vector<RunFigures> runs;
  bool sigterm_tested = false;
  struct Plan_ {
    std::string backend;
    int strides;
  };
  std::vector<Plan_> plans{{"sim", a.strides}, {"hw", a.strides}};
  for (std::size_t pi = 0; pi < plans.size(); ++pi) {
    const std::string backend = plans[pi].backend;
    const int target = plans[pi].strides;
    const bool extra = pi >= 2;  // SIGTERM run (only when both runs above ended with a fall)
    RunFigures fig;
    fig.name = std::string(backend == "sim" ? "sim-node" : "hw-bridge") + (extra ? "-term" : "");
    const std::string dir = a.work + "/" + backend + (extra ? "_term" : "");
    fs::create_directories(dir + "/out/continuous_h");
    for (const char* d : {"planner", "sim", "hw_bridge", "learner"})
      fs::create_directory_symlink(a.src + "/" + d, dir + "/" + d);
    fs::create_symlink(hdir + "/H.json", dir + "/out/continuous_h/H.json");

    pronk::services::Node node("e2e_swap_" + backend);
    std::mutex mu;
    std::vector<pronk_msgs::msg::LearningStatus> statuses;
    std::set<std::uint64_t> profile_ids;
    int results = 0;
    auto st_sub = node.createSubscription<pronk_msgs::msg::LearningStatus>(
        "/pronk/learning_status", pronk::services::Qos::Default(),
        [&](const pronk_msgs::msg::LearningStatus& m) {
          std::lock_guard<std::mutex> lock(mu);
          statuses.push_back(m);
        });
    auto ff_sub = node.createSubscription<pronk_msgs::msg::FeedforwardProfile>(
        "/pronk/feedforward", pronk::services::Qos::Latched(),
        [&](const pronk_msgs::msg::FeedforwardProfile& m) {
          std::lock_guard<std::mutex> lock(mu);
          profile_ids.insert(m.profile_id());
        });
    long ff_accepted = -1;  // the bridge's diagnostics
    std::map<std::string, std::string> diag;
    auto diag_sub = node.createSubscription<pronk_msgs::msg::Diagnostics>(
        "/pronk/diagnostics", pronk::services::Qos::Default(),
        [&](const pronk_msgs::msg::Diagnostics& m) {
          std::lock_guard<std::mutex> lock(mu);
          for (const auto& kv : m.values()) {
            diag[kv.key()] = kv.value();
            if (kv.key() == "feedforward_accepted")
              ff_accepted = std::max(ff_accepted, std::stol(kv.value()));
          }
        });
    auto sr_sub = node.createSubscription<pronk_msgs::msg::StrideResult>(
        "/pronk/stride_result", pronk::services::Qos::Default(),
        [&](const pronk_msgs::msg::StrideResult&) {
          std::lock_guard<std::mutex> lock(mu);
          ++results;
        });
    const auto t0 = Clock::now();
    const std::string log = dir + "/launch.log";
    const pid_t launch =
        spawn({a.bin + "/pronk-launch", backend == "sim" ? sim_launch : hw_launch}, log, dir);
    // Strides: count RUNNING statuses whose message starts with "stride ".
    auto strideCount = [&] {
      std::lock_guard<std::mutex> lock(mu);
      int n = 0;
      for (const auto& s : statuses)
        if (s.state() == StatusC::STATE_RUNNING && s.message().rfind("stride ", 0) == 0) ++n;
      return n;
    };
    auto last_progress = Clock::now();
    int last_n = 0;
    bool ended_by_itself = false;
    int self_exit = -1;
    // Start-up (DDS discovery, 2 s of standstill, bridge enable) + strides.
    while (strideCount() < target) {
      if (!running(launch, &self_exit)) {
        ended_by_itself = true;
        break;
      }
      const int n = strideCount();
      if (n != last_n) {
        last_n = n;
        last_progress = Clock::now();
      }
      const double limit = n == 0 ? 60.0 : a.stride_timeout_s;
      if (Clock::now() - last_progress > std::chrono::duration<double>(limit)) break;
      std::this_thread::sleep_for(50ms);
    }
    check(!ended_by_itself || strideCount() >= 1,
          fig.name + ": learner ran strides before the launch ended (" +
              std::to_string(strideCount()) + ")");
    if (!ended_by_itself) kill(launch, SIGTERM);
    fig.launch_exit = ended_by_itself ? self_exit : waitExit(launch, 30s);
    fig.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    std::this_thread::sleep_for(200ms);
    const std::string out = dir + "/out/continuous_dds";
    const std::string launch_log = slurp(log);
    if (!ended_by_itself) {
      sigterm_tested = true;
      check(fig.launch_exit == 128 + SIGTERM, fig.name + ": pronk-launch exits 143 on SIGTERM (" +
                                                  std::to_string(fig.launch_exit) + ")");
      check(launch_log.find("SIGKILL") == std::string::npos,
            fig.name + ": every process stopped on SIGTERM within the grace period");
    }
    if (backend == "hw")
      check(launch_log.find("shutdown: motors disabled") != std::string::npos || ended_by_itself,
            fig.name + ": the bridge disabled the motors in order on SIGTERM");

    // Files.
    const auto rows = readCsv(out + "/strides.csv");
    for (const auto& r : rows) {
      const bool ok = r.count("plant_status") && r.at("plant_status") == "ok";
      if (!ok) {
        if (r.count("plant_status") && r.at("plant_status").rfind("fell", 0) == 0) {
          fig.fell = true;
          fig.fall_stride = static_cast<int>(fig.mae.size());
        }
        break;
      }
      fig.mae.push_back(num(r, "mae"));
      fig.dist.push_back(num(r, "distance_m"));
      fig.apex.push_back(static_cast<int>(num(r, "ended_at_apex")));
      fig.flight.push_back(num(r, "t_takeoff_s") >= 0.0 ? 1 : 0);
    }
    {
      std::lock_guard<std::mutex> lock(mu);
      fig.profiles = static_cast<int>(profile_ids.size());
      fig.results = results;
    }
    fig.statuses = strideCount();
    nlohmann::json summary;
    try {
      summary = nlohmann::json::parse(slurp(out + "/summary.json"));
      fig.status = summary.value("status", "");
    } catch (...) {
    }
    printFigures(fig);

    const int n_ok = static_cast<int>(fig.mae.size());
    if (ended_by_itself) {
      // The learner ends by itself only on a fall (or a failure): status FAILED, exit 1.
      check(fig.fell && summary.value("falls", 0) == 1,
            fig.name + ": the learner ended by itself because of a detected fall");
      check(fig.launch_exit == 1, fig.name + ": pronk-launch exits 1 after the learner's fall (" +
                                      std::to_string(fig.launch_exit) + ")");
      check(launch_log.find("SIGKILL") == std::string::npos,
            fig.name + ": the plant stopped when the learner ended");
      bool failed_status = false;
      {
        std::lock_guard<std::mutex> lock(mu);
        for (const auto& st : statuses)
          failed_status = failed_status || st.state() == StatusC::STATE_FAILED;
      }
      check(failed_status, fig.name + ": final FAILED status published after the fall");
    }
    check(fig.statuses >= std::min(target, n_ok) && fig.statuses >= 1,
          fig.name + ": one RUNNING status per stride (" + std::to_string(fig.statuses) + ")");
    bool finite = n_ok > 0;
    for (double m : fig.mae) finite = finite && std::isfinite(m) && m > 0.0;
    check(finite, fig.name + ": finite MAE for every completed stride");
    check(fig.profiles >= std::max(1, std::min(fig.statuses, target) - 1),
          fig.name + ": a feedforward profile per stride (" + std::to_string(fig.profiles) + ")");
    check(fig.results >= std::min(fig.statuses, target) - 1,
          fig.name + ": a stride result per stride (" + std::to_string(fig.results) + ")");
    // The plant executed the profiles: its own count (sim node: "feedforward started N" when it
    // stops; bridge: feedforward_accepted on /pronk/diagnostics), and physically: the robot, which
    // stands passively without a profile, takes off in the strides.
    if (backend == "sim") {
      const auto k = launch_log.find("feedforward started ");
      if (k != std::string::npos) fig.plant_profiles = std::stol(launch_log.substr(k + 19));
    } else {
      std::lock_guard<std::mutex> lock(mu);
      fig.plant_profiles = ff_accepted;
      long clamps = 0;
      for (const auto& [k, v] : diag)
        if (k.find(".torque_clamps") != std::string::npos) clamps += std::stol(v);
      std::printf(
          "bridge diagnostics: mode %s, watchdog_trips %s, commands accepted %s / "
          "rejected %s, feedforward rejected %s, torque clamps %ld (joint-ticks), plant "
          "time %s s, plant lag behind the wall clock %s ms\n",
          diag["mode"].c_str(), diag["watchdog_trips"].c_str(), diag["commands_accepted"].c_str(),
          diag["commands_rejected"].c_str(), diag["feedforward_rejected"].c_str(), clamps,
          diag["sim_plant_time_s"].c_str(), diag["sim_plant_lag_ms"].c_str());
    }
    check(fig.plant_profiles >= std::min(fig.statuses, target) - 1 && fig.plant_profiles >= 1,
          fig.name + ": the plant reports the profiles executed (" +
              std::to_string(fig.plant_profiles) + ")");
    int apex = 0, flight = 0;
    for (int x : fig.apex) apex += x;
    for (int x : fig.flight) flight += x;
    check(flight >= kMinTakeoffs, fig.name + ": the robot takes off in the strides (" +
                                      std::to_string(flight) + " of " + std::to_string(n_ok) +
                                      "; " + std::to_string(apex) + " ended at an apex)");
    // A fall, or a run that ended before its strides, fails the test.
    check(!fig.fell && !ended_by_itself && n_ok >= target,
          fig.name + ": every stride completed without a fall (" + std::to_string(n_ok) + " of " +
              std::to_string(target) + (fig.fell ? ", fell" : "") + ")");
    // Distance is printed, not checked (see kMinTakeoffs): hopping in place nets ~0 m too.
    std::printf("%s: travelled %+.3f m\n", fig.name.c_str(),
                fig.dist.empty() ? 0.0 : fig.dist.back());
    for (const char* f : {"weights.json", "weights_best.json", "summary.json", "H.json"})
      check(fs::exists(out + "/" + f), fig.name + ": " + f + " written");
    try {
      const auto w = nlohmann::json::parse(slurp(out + "/weights.json"));
      bool ok = w.contains("weights_Nms") && w["weights_Nms"].size() == 18;
      for (const auto& x : w["weights_Nms"]) ok = ok && std::isfinite(x.get<double>());
      check(ok, fig.name + ": weights.json holds 18 finite weights");
    } catch (const std::exception& e) {
      check(false, fig.name + ": weights.json parses (" + e.what() + ")");
    }
    if (!ended_by_itself)
      check(fig.status == "interrupted",
            fig.name + ": summary status 'interrupted' after SIGTERM ('" + fig.status + "')");
    runs.push_back(fig);
    // Both runs ended with a fall: check the SIGTERM path in one more, short run.
    if (pi == 1 && !sigterm_tested) plans.push_back({"hw", 2});
  }
  check(sigterm_tested, "the SIGTERM path was exercised");

  // Same behaviour on both backends and in process: the first stride runs the same profile from
  // the same standstill, so its MAE must agree; the mean over the strides too.
  check(runs.size() >= 2 && !runs[0].mae.empty() && !runs[1].mae.empty() && !inproc.mae.empty(),
        "both DDS runs and the in-process run completed strides");
  if (runs.size() >= 2 && !runs[0].mae.empty() && !runs[1].mae.empty() && !inproc.mae.empty()) {
    const double m0 = runs[0].mae[0], m1 = runs[1].mae[0];
    // Stride 0 ends at a marginal apex or at max_end_s depending on a few mm/s of zd, which
    // moves its MAE (observed: 0.461 vs 0.452 idle, 0.461 vs 0.570 at load average ~20); the
    // mean over the strides is the tighter comparison.
    check(std::abs(m0 - m1) <= 0.25 * std::max(m0, m1),
          "first-stride MAE agrees between sim-node and hw-bridge within 25 % (" +
              std::to_string(m0) + " vs " + std::to_string(m1) + ")");
    auto mean = [](const std::vector<double>& v) {
      double s = 0.0;
      for (double x : v) s += x;
      return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
    };
    const double a0 = mean(runs[0].mae), a1 = mean(runs[1].mae), ai = mean(inproc.mae);
    // Observed: 2.5 % apart idle, 6 % at load average ~20.
    check(std::abs(a0 - a1) <= 0.12 * std::max(a0, a1) &&
              std::abs(a0 - ai) <= 0.12 * std::max(a0, ai) &&
              std::abs(a1 - ai) <= 0.12 * std::max(a1, ai),
          "mean MAE over the strides agrees within 12 % (sim-node " + std::to_string(a0) +
              ", hw-bridge " + std::to_string(a1) + ", in process " + std::to_string(ai) + ")");
    if (!inproc.mae.empty())
      std::printf("first-stride MAE: in process %.4f, sim-node %.4f, hw-bridge %.4f\n",
                  inproc.mae[0], m0, m1);
  }
  std::printf("e2e_swap: %d failure(s), %.1f s wall\n", check.failures(),
              std::chrono::duration<double>(Clock::now() - t_all).count());
  return check.failures() == 0 ? 0 : 1;
}
