// bench_learner: where the time of an episodic learning run goes, per phase (H identification,
// iterations, H re-identifications): episodes, wall, CPU, episodes per second, in process and
// over DDS (pronk-learner with `pronk-sim-node episode` workers), and the scaling of the H
// identification with the number of workers (docs/learner.md "Speed").
//
//   bench_learner [--plan FILE] [--config FILE] [--sim-config FILE] [--iterations 150]
//                 [--workers 2] [--h-scaling 1,2,4] [--dds 1,2,4] [--in-flight 1,2]
//                 [--repeat N] [--h-repeat N] [--bin DIR] [--out DIR]
//
// Defaults: planner/examples/elastic_plan.json, the learner config pronk-learn picks for the plan
// (episodic.yaml, or episodic_stiff.yaml for a rigid-leg plan) and the plant it names.
// --dds starts the worker processes and pronk-learner itself (binaries from --bin, default the
// directory of this executable): run it inside a network namespace, e.g.
//   tests/netns_run.sh build/bin/bench_learner --dds 1,2,4
// --in-flight 1,2 runs every --dds set once per depth (pronk-learner --in-flight: requests
// outstanding per worker); --repeat N repeats the in-process run, the in-process H scaling and
// every DDS run N times, interleaved, and prints one scaling table per repetition, so ratios come
// from runs made at the same time, then the median and quartiles over the repetitions; --repeat 0
// skips the whole DDS runs.
// --h-repeat N (with --dds 1,2,4): the H identification batch alone, N rounds, over DDS with the
// same worker processes kept alive (the learner side is a DdsEpisodicPlant in this process, as
// in pronk-learner) and in process with as many threads, interleaved; median and quartiles of
// the walls and of the per-round speed-ups, where the DDS batch's time goes, and a check that H
// is identical for every worker count (bench_h_scaling.hpp).
// CPU times: in process = this process (all threads); DDS = the learner process and the sum of
// the workers' CPU during the run (/proc/PID/stat). The machine may be shared: compare CPU times
// and ratios, not absolute walls.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "pronk/common/plan.hpp"
#include "pronk/learner/config.hpp"
#include "pronk/learner/learning.hpp"
#include "pronk/learner/metered_plant.hpp"
#include "pronk/learner/sim_plant.hpp"
#include "pronk/testing/child_process.hpp"

#include "bench_stats.hpp"
#ifdef PRONK_BENCH_DDS
#include "bench_h_scaling.hpp"
#endif

namespace {

using namespace pronk;
using namespace pronk::learner;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "bench_learner: %s\nusage: bench_learner [--plan FILE] [--config FILE] "
               "[--sim-config FILE] [--iterations N] [--workers N] [--h-scaling 1,2,4] "
               "[--dds 1,2,4] [--in-flight 1,2] [--repeat N] [--h-repeat N] [--bin DIR] "
               "[--out DIR]\n",
               why.c_str());
  std::exit(2);
}

std::vector<int> intList(const std::string& flag, const std::string& v) {
  std::vector<int> out;
  std::stringstream ss(v);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const long n = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || n < 1 || n > 64) usage(flag + ": expected a list of 1..64");
    out.push_back(static_cast<int>(n));
  }
  if (out.empty()) usage(flag + ": empty list");
  return out;
}

/// utime + stime of a live process, s (0 if it cannot be read).
double processCpuOf(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::stringstream ss(text.substr(close + 2));
  std::string field;
  std::vector<std::string> fields;
  while (ss >> field) fields.push_back(field);
  if (fields.size() < 13) return 0.0;  // fields[11] = utime, [12] = stime (stat fields 14, 15)
  return (std::stod(fields[11]) + std::stod(fields[12])) /
         static_cast<double>(sysconf(_SC_CLK_TCK));
}

std::vector<double> maeColumn(const std::string& csv) {
  std::ifstream f(csv);
  std::string line;
  std::vector<double> out;
  std::getline(f, line);  // header
  while (std::getline(f, line)) {
    const auto a = line.find(','), b = line.find(',', a + 1);
    if (a == std::string::npos) continue;
    out.push_back(std::stod(line.substr(a + 1, b - a - 1)));
  }
  return out;
}

struct InProcess {
  std::vector<PhaseStats> phases;
  double wall_s = 0.0, cpu_s = 0.0;
  std::vector<double> mae;
  int reused = 0;
  LearnStatus status = LearnStatus::kCompleted;
};

InProcess runInProcess(const FilcProblem& problem, const sim::SimConfig& sim_cfg, int workers,
                       int iterations) {
  auto sim_plant = makeSimEpisodicPlant(sim_cfg, workers);
  MeteredEpisodicPlant plant(*sim_plant, "H identification");
  InProcess r;
  const auto t0 = Clock::now();
  const double c0 = processCpuSeconds();
  const LiftedModel model = identifyLiftedModel(problem, plant);
  EpisodicOptions opt;
  opt.iterations = iterations;
  opt.record_final_trajectory = false;
  opt.on_phase = [&](const std::string& name) { plant.setPhase(name); };
  opt.on_iteration = [&](const IterationRecord& rec) { r.mae.push_back(rec.mae); };
  const EpisodicOutcome out = runEpisodic(problem, model, plant, opt);
  r.wall_s = since(t0);
  r.cpu_s = processCpuSeconds() - c0;
  r.phases = plant.phases();
  r.reused = out.reused_episodes;
  r.status = out.status;
  return r;
}

/// Wall of one H identification in process with n threads (CPU in *cpu_s).
double inProcessH(const FilcProblem& problem, const sim::SimConfig& sim_cfg, int n,
                  double* cpu_s = nullptr) {
  auto p = makeSimEpisodicPlant(sim_cfg, n);
  const auto t0 = Clock::now();
  const double c0 = processCpuSeconds();
  identifyLiftedModel(problem, *p);
  const double w = since(t0);
  if (cpu_s) *cpu_s = processCpuSeconds() - c0;
  return w;
}

struct DdsRun {
  int workers = 0, in_flight = 1;
  nlohmann::json summary;
  double worker_cpu_s = 0.0;
  double max_mae_diff = NAN;
  bool ok = false;
};

DdsRun runDds(const std::string& bin, const std::string& out_dir, int n, const std::string& plan,
              const std::string& config, const std::string& sim_config_file, int iterations,
              const std::vector<double>& mae_ref, int in_flight) {
  DdsRun r;
  r.workers = n;
  r.in_flight = in_flight;
  const std::string dir =
      out_dir + "/dds_" + std::to_string(n) + "_inflight_" + std::to_string(in_flight);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::vector<pid_t> workers;
  std::string list;
  for (int k = 0; k < n; ++k) {
    const std::string name = "/pronk/sim/episode_bench_" + std::to_string(k);
    list += (list.empty() ? "" : ",") + name;
    workers.push_back(pronk::testing::spawnProcess(
        {bin + "/pronk-sim-node", "episode", "--service", name, "--config", sim_config_file},
        {dir + "/worker_" + std::to_string(k) + ".log", "", false}));
  }
  // Worker CPU before the run (start-up, model loading) is not the learner's.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const pid_t learner = pronk::testing::spawnProcess(
      {bin + "/pronk-learner", "--plan", plan, "--config", config, "--sim-config", sim_config_file,
       "--iterations", std::to_string(iterations), "--out", dir, "--workers", list, "--wait-s",
       "60", "--call-timeout-s", "60", "--in-flight", std::to_string(in_flight)},
      {dir + "/learner.log", "", false});
  // The learner waits for every worker before it starts: worker CPU from then on is the run's.
  std::vector<double> cpu0(workers.size(), 0.0);
  for (std::size_t k = 0; k < workers.size(); ++k) cpu0[k] = processCpuOf(workers[k]);
  std::vector<double> cpu1 = cpu0;
  int status = 0;
  while (waitpid(learner, &status, WNOHANG) == 0) {
    for (std::size_t k = 0; k < workers.size(); ++k) {
      const double c = processCpuOf(workers[k]);
      if (c > 0.0) cpu1[k] = c;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (pid_t p : workers) kill(p, SIGTERM);
  for (pid_t p : workers) pronk::testing::waitExit(p, std::chrono::seconds(15));
  for (std::size_t k = 0; k < workers.size(); ++k) r.worker_cpu_s += cpu1[k] - cpu0[k];
  const bool exited0 = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::ifstream sf(dir + "/summary.json");
  if (!sf) {
    std::fprintf(stderr, "bench_learner: DDS run with %d worker(s) wrote no summary (see %s)\n", n,
                 (dir + "/learner.log").c_str());
    return r;
  }
  r.summary = nlohmann::json::parse(sf);
  const std::vector<double> mae = maeColumn(dir + "/learning.csv");
  if (mae.size() == mae_ref.size()) {
    r.max_mae_diff = 0.0;
    for (std::size_t i = 0; i < mae.size(); ++i)
      r.max_mae_diff = std::max(r.max_mae_diff, std::abs(mae[i] - mae_ref[i]));
  }
  r.ok = exited0;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::string plan_file = std::string(PRONK_SOURCE_DIR) + "/planner/examples/elastic_plan.json";
  std::string config_file, sim_cfg_file, out_dir = "/tmp/bench_learner", bin;
  int iterations = 150, workers = 2;
  std::vector<int> h_scaling, dds, in_flight{2};
  int repeat = 1, h_repeat = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) usage(f + ": missing value");
      return argv[++i];
    };
    if (f == "--plan")
      plan_file = val();
    else if (f == "--config")
      config_file = val();
    else if (f == "--sim-config")
      sim_cfg_file = val();
    else if (f == "--iterations")
      iterations = intList(f, val()).front();
    else if (f == "--workers")
      workers = intList(f, val()).front();
    else if (f == "--h-scaling")
      h_scaling = intList(f, val());
    else if (f == "--dds")
      dds = intList(f, val());
    else if (f == "--in-flight")
      in_flight = intList(f, val());
    else if (f == "--repeat") {
      const std::string v = val();
      repeat = v == "0" ? 0 : intList(f, v).front();
    } else if (f == "--h-repeat")
      h_repeat = intList(f, val()).front();
    else if (f == "--bin")
      bin = val();
    else if (f == "--out")
      out_dir = val();
    else
      usage("unknown argument " + f);
  }
  if (bin.empty()) bin = std::filesystem::canonical("/proc/self/exe").parent_path().string();
  try {
    const Plan plan = readPlanFile(plan_file);
    if (config_file.empty()) {
      bool rigid = true;
      for (double k : plan.params.k_Nm_per_rad) rigid = rigid && k == 0.0;
      config_file = std::string(PRONK_SOURCE_DIR) + "/learner/config/" +
                    (rigid ? "episodic_stiff.yaml" : "episodic.yaml");
    }
    const FilcConfig cfg = loadFilcConfig(config_file);
    if (sim_cfg_file.empty()) {
      const std::string rel = cfg.sim_config.empty() ? "sim/config/default.yaml" : cfg.sim_config;
      sim_cfg_file = rel.front() == '/' ? rel : std::string(PRONK_SOURCE_DIR) + "/" + rel;
    }
    sim::SimConfig sim_cfg = sim::loadSimConfig(sim_cfg_file);
    const bool com = cfg.output_point == "com";
    sim_cfg.outputs.point =
        com ? sim::OutputConfig::Point::kCenterOfMass : sim::OutputConfig::Point::kTrunkOrigin;
    const FilcProblem problem(plan, cfg);
    std::printf(
        "plan '%s' (stride %.3f s), config %s, plant %s (outputs %s), %d basis columns, "
        "%d iterations, %u hardware threads\n",
        plan.case_name.c_str(), plan.strideTime(), config_file.c_str(), sim_cfg_file.c_str(),
        cfg.output_point.c_str(), problem.numColumns(), iterations,
        std::thread::hardware_concurrency());

    // In process: the whole run, per phase.
    const InProcess ip = runInProcess(problem, sim_cfg, workers, iterations);
    std::printf(
        "\nin process, %d worker thread(s): final MAE %.4e (%s), %d iterations reused an "
        "identification's d episode\n",
        workers, ip.mae.empty() ? NAN : ip.mae.back(), toString(ip.status).c_str(), ip.reused);
    std::printf("%s", formatPhaseTable(ip.phases, ip.wall_s, ip.cpu_s).c_str());

    // H identification alone with 1, 2, 4 ... threads.
    if (!h_scaling.empty()) {
      std::printf("\nH identification in process (%d episodes):\n%8s %9s %9s %9s\n",
                  problem.numColumns() + 1, "threads", "wall_s", "cpu_s", "speed-up");
      double first = 0.0;  // speed-up relative to the first entry of the list
      for (int n : h_scaling) {
        double c = 0.0;
        const double w = inProcessH(problem, sim_cfg, n, &c);
        if (first == 0.0) first = w;
        std::printf("%8d %9.3f %9.3f %9.2f\n", n, w, c, first / w);
      }
    }

    if (!dds.empty()) {
      // The workers must report the point the learner config learns on.
      std::filesystem::create_directories(out_dir);
      const std::string worker_cfg = out_dir + "/worker_sim.yaml";
      {
        std::ifstream in(sim_cfg_file);
        std::stringstream ss;
        ss << in.rdbuf();
        std::string text = ss.str();
        const std::string from = com ? "\n  point: trunk_origin" : "\n  point: com";
        const std::string to = com ? "\n  point: com" : "\n  point: trunk_origin";
        const auto pos = text.find(from);
        if (pos != std::string::npos) text.replace(pos, from.size(), to);
        if (text.find(to) == std::string::npos)
          throw std::runtime_error(sim_cfg_file + ": no outputs.point line to set");
        std::ofstream(worker_cfg) << text;
      }
      if (h_repeat > 0) {
#ifdef PRONK_BENCH_DDS
        bench::HScalingOptions ho;
        ho.workers = dds;
        ho.repeat = h_repeat;
        ho.in_flight = in_flight;
        ho.bin = bin;
        ho.out_dir = out_dir;
        ho.worker_sim_config = worker_cfg;
        if (!bench::runHScaling(problem, sim_cfg, ho)) return 1;
#else
        usage("--h-repeat: built without pronk::services");
#endif
      }
      if (repeat > 0)
        std::printf("\nover DDS (pronk-learner + N pronk-sim-node episode workers, %s):\n",
                    worker_cfg.c_str());
      // Per (in flight, workers): the repetitions' ratios, summarised after the last one.
      std::map<std::pair<int, int>, std::vector<double>> vs_inproc, h_speedup, reid_speedup,
          cpu_vs_inproc;
      std::vector<double> ip_h_speedup;
      for (int rep = 0; rep < repeat; ++rep) {
        // An in-process run and H scaling next to each repetition: ratios at the same load.
        const InProcess ipr = rep == 0 ? ip : runInProcess(problem, sim_cfg, workers, iterations);
        const double h1 = inProcessH(problem, sim_cfg, 1), h2 = inProcessH(problem, sim_cfg, 2);
        std::vector<DdsRun> runs;
        for (int depth : in_flight) {
          for (int n : dds) {
            runs.push_back(runDds(bin, out_dir, n, plan_file, config_file, worker_cfg, iterations,
                                  ipr.mae, depth));
            const DdsRun& r = runs.back();
            if (r.summary.is_null()) continue;
            std::vector<PhaseStats> phases;
            for (const auto& p : r.summary.value("phases", nlohmann::json::array())) {
              PhaseStats st{p.value("phase", std::string())};
              st.calls = p.value("calls", 0);
              st.episodes = p.value("episodes", 0);
              st.wall_s = p.value("wall_s", 0.0);
              st.cpu_s = p.value("cpu_s", 0.0);
              phases.push_back(st);
            }
            const double wall = r.summary.value("total_wall_s", 0.0);
            std::printf(
                "\nrepetition %d, %d worker(s), %d request(s) in flight per worker: status %s, "
                "final MAE %.4e, max |MAE - in-process MAE| over the iterations %.2e, workers' "
                "CPU %.3f s, learner CPU %.3f s\n",
                rep + 1, n, depth, r.summary.value("status", std::string("?")).c_str(),
                r.summary.value("last_iteration_mae", NAN), r.max_mae_diff, r.worker_cpu_s,
                r.summary.value("total_cpu_s", 0.0));
            std::printf(
                "%s", formatPhaseTable(phases, wall, r.summary.value("total_cpu_s", 0.0)).c_str());
          }
        }
        // Scaling table: H identification, re-identification batches and the whole run vs in
        // process; speed-ups relative to the first --dds entry of the same depth.
        std::printf(
            "\nrepetition %d: in process %.3f s wall; H identification in process 1 / 2 threads "
            "%.3f / %.3f s (%.2fx)\n",
            rep + 1, ipr.wall_s, h1, h2, h2 > 0 ? h1 / h2 : 0.0);
        ip_h_speedup.push_back(h2 > 0 ? h1 / h2 : NAN);
        std::printf("%9s %8s %9s %9s %10s %10s %11s %10s %12s %9s %12s %10s\n", "in_flight",
                    "workers", "H_wall_s", "H_speedup", "reid_wall_s", "reid_speedup", "run_wall_s",
                    "vs_inproc", "call-worker_ms", "batch_use", "worker_cpu_s", "max_dMAE");
        double h_first = 0.0, reid_first = 0.0;
        int depth_first = -1;
        for (const DdsRun& r : runs) {
          if (r.summary.is_null()) continue;
          double h = 0.0, open_loop = 0.0, reid = 0.0;
          for (const auto& p : r.summary.value("phases", nlohmann::json::array())) {
            const std::string name = p.value("phase", std::string());
            if (name == "H identification") h = p.value("wall_s", 0.0);
            if (name == "open loop") open_loop = p.value("wall_s", 0.0);
            if (name == "H re-identification") reid = p.value("wall_s", 0.0);
          }
          if (r.in_flight != depth_first) {
            depth_first = r.in_flight;
            h_first = h;
            reid_first = reid;
          }
          // Identification + iterations + re-identifications (the open loop is not in process).
          const double run_wall = r.summary.value("total_wall_s", 0.0) - open_loop;
          // Learner-side call time minus the workers' handler time, per call: the round trip
          // plus (with more than one in flight) the wait behind the worker's other request.
          const double calls = r.summary.value("episode_calls", 0.0);
          const double overhead_ms = calls > 0 ? 1e3 *
                                                     (r.summary.value("episode_call_s", 0.0) -
                                                      r.summary.value("worker_episode_s", 0.0)) /
                                                     calls
                                               : 0.0;
          // Identification batches: the workers' handler time / (first request .. last reply).
          const double span = r.summary.value("batch_worker_span_s", 0.0);
          const double use = span > 0 ? r.summary.value("batch_worker_busy_s", 0.0) / span : 0.0;
          std::printf(
              "%9d %8d %9.3f %9.2f %10.3f %10.2f %11.3f %10.2f %12.2f %9.3f %12.3f %10.2e\n",
              r.in_flight, r.workers, h, h > 0 ? h_first / h : 0.0, reid,
              reid > 0 ? reid_first / reid : 0.0, run_wall,
              ipr.wall_s > 0 ? run_wall / ipr.wall_s : 0.0, overhead_ms, use, r.worker_cpu_s,
              r.max_mae_diff);
          const std::pair<int, int> key{r.in_flight, r.workers};
          vs_inproc[key].push_back(ipr.wall_s > 0 ? run_wall / ipr.wall_s : NAN);
          // CPU of the whole DDS run (workers + learner) against the in-process run's: the
          // load-independent part of the comparison.
          cpu_vs_inproc[key].push_back(
              ipr.cpu_s > 0 ? (r.worker_cpu_s + r.summary.value("total_cpu_s", 0.0)) / ipr.cpu_s
                            : NAN);
          h_speedup[key].push_back(h > 0 ? h_first / h : NAN);
          reid_speedup[key].push_back(reid > 0 ? reid_first / reid : NAN);
        }
      }
      if (repeat > 1) {
        const auto q = pronk::learner::bench::quantile;
        std::printf(
            "\nover the %d repetitions, median [quartiles]: in-process H identification 2 / 1 "
            "threads %.2f [%.2f, %.2f]\n%9s %8s %20s %20s %20s %20s\n",
            repeat, q(ip_h_speedup, 0.5), q(ip_h_speedup, 0.25), q(ip_h_speedup, 0.75), "in_flight",
            "workers", "run / in-process", "H speed-up", "reid speed-up", "CPU / in-process");
        for (const auto& [key, v] : vs_inproc) {
          const auto& hs = h_speedup[key];
          const auto& rs = reid_speedup[key];
          const auto& cs = cpu_vs_inproc[key];
          std::printf(
              "%9d %8d %6.2f [%5.2f, %5.2f] %6.2f [%5.2f, %5.2f] %6.2f [%5.2f, %5.2f] %6.2f "
              "[%5.2f, "
              "%5.2f]\n",
              key.first, key.second, q(v, 0.5), q(v, 0.25), q(v, 0.75), q(hs, 0.5), q(hs, 0.25),
              q(hs, 0.75), q(rs, 0.5), q(rs, 0.25), q(rs, 0.75), q(cs, 0.5), q(cs, 0.25),
              q(cs, 0.75));
        }
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_learner: %s\n", e.what());
    return 1;
  }
  return 0;
}
