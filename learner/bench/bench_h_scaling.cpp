#include "bench_h_scaling.hpp"
#include "bench_stats.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <thread>

#include "../node/dds_episodic_plant.hpp"
#include "pronk/learner/metered_plant.hpp"
#include "pronk/learner/sim_plant.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/testing/child_process.hpp"

namespace pronk::learner::bench {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

/// utime + stime of a live process, s (0 if it cannot be read).
double cpuOf(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::stringstream ss(text.substr(close + 2));
  std::vector<std::string> fields;
  for (std::string x; ss >> x;) fields.push_back(x);
  if (fields.size() < 13) return 0.0;  // stat fields 14, 15: utime, stime
  return (std::stod(fields[11]) + std::stod(fields[12])) /
         static_cast<double>(sysconf(_SC_CLK_TCK));
}

/// Context switches (voluntary + involuntary) of all threads of this process: the learner
/// side's thread wake-ups, independent of the load.
double contextSwitches() {
  double sum = 0.0;
  std::error_code ec;
  for (const auto& t : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    std::ifstream f(t.path() / "status");
    for (std::string line; std::getline(f, line);) {
      const auto colon = line.find(':');
      if (colon == std::string::npos) continue;
      const std::string key = line.substr(0, colon);
      if (key == "voluntary_ctxt_switches" || key == "nonvoluntary_ctxt_switches")
        sum += std::stod(line.substr(colon + 1));
    }
  }
  return sum;
}

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Quartiles {
  double q1, med, q3;
};
Quartiles quartiles(const std::vector<double>& v) {
  return {quantile(v, 0.25), quantile(v, 0.5), quantile(v, 0.75)};
}

/// Per case (in-flight depth, worker count): what the rounds measured.
struct Samples {
  std::vector<double> dds_wall, ip_wall, dds_speedup, ip_speedup;
  // DDS batch breakdown (medians over rounds are printed): the busiest worker's handler time,
  // its episodes, the largest first-request latency, the tail after the last worker's last
  // reply, and learner call time minus handler time per call.
  std::vector<double> max_busy, start, tail, gap_per_call, handler_per_episode;
  std::vector<double> most_episodes;
  // CPU summed over the rounds (the workers' is read in clock ticks: only the sum is precise).
  double learner_cpu = 0.0, workers_cpu = 0.0, ip_cpu = 0.0, learner_cs = 0.0;
};

}  // namespace

bool runHScaling(const FilcProblem& problem, const sim::SimConfig& sim_cfg,
                 const HScalingOptions& opt) {
  const int n_max = *std::max_element(opt.workers.begin(), opt.workers.end());
  std::filesystem::create_directories(opt.out_dir);
  std::vector<pid_t> pids;
  std::vector<std::string> names;
  for (int k = 0; k < n_max; ++k) {
    names.push_back("/pronk/sim/episode_hbench_" + std::to_string(k));
    pids.push_back(pronk::testing::spawnProcess(
        {opt.bin + "/pronk-sim-node", "episode", "--service", names.back(), "--config",
         opt.worker_sim_config},
        {opt.out_dir + "/hworker_" + std::to_string(k) + ".log", "", false}));
  }
  bool ok = true;
  {
    services::Node node("bench_learner");
    std::vector<std::shared_ptr<DdsEpisodicPlant::EpisodeClient>> clients;
    for (const auto& n : names) clients.push_back(node.createClient<pronk::srv::Episode>(n));
    const auto deadline = Clock::now() + 60s;
    for (auto& c : clients) {
      while (!c->waitForService(100ms) && Clock::now() < deadline) {
      }
    }
    for (std::size_t k = 0; k < clients.size(); ++k) {
      if (!clients[k]->waitForService(0ns)) {
        std::fprintf(stderr, "bench_learner: worker %s did not come up within 60 s\n",
                     names[k].c_str());
        ok = false;
      }
    }
    if (ok) {
      // Cases: every --in-flight depth x worker count. Per case one DDS plant (caller pool,
      // graph monitor) over the first n workers and one in-process plant with n threads, all
      // kept for the whole measurement.
      std::vector<std::unique_ptr<DdsEpisodicPlant>> dds;
      std::vector<std::unique_ptr<EpisodicPlant>> ip;
      std::vector<int> case_n, case_depth;
      std::vector<std::size_t> case_first;  // the case with the first worker count, same depth
      for (int depth : opt.in_flight)
        for (int n : opt.workers) {
          case_first.push_back(case_n.size() - (case_n.size() % opt.workers.size()));
          case_n.push_back(n);
          case_depth.push_back(depth);
        }
      for (std::size_t c = 0; c < case_n.size(); ++c) {
        const int n = case_n[c];
        const auto un = static_cast<std::size_t>(n);
        dds.push_back(std::make_unique<DdsEpisodicPlant>(
            node,
            std::vector<std::shared_ptr<DdsEpisodicPlant::EpisodeClient>>(clients.begin(),
                                                                          clients.begin() + un),
            std::vector<std::string>(names.begin(), names.begin() + un),
            std::vector<bool>(un, true), sim_cfg, std::chrono::seconds(60),
            std::chrono::seconds(60), case_depth[c]));
        ip.push_back(makeSimEpisodicPlant(sim_cfg, n));
      }
      const std::size_t m = case_n.size();
      std::vector<Samples> s(m);
      LiftedModel h_first_dds, h_ip;
      double max_dds_ip = 0.0;
      bool h_identical = true;
      const int episodes = problem.numColumns() + 1;
      for (int round = -1; round < opt.repeat && ok; ++round) {  // round -1: warm-up
        std::vector<double> dds_w(m), ip_w(m);
        for (std::size_t j = 0; j < m; ++j) {
          const std::size_t i = (j + static_cast<std::size_t>(round + 1)) % m;  // rotate order
          double wc0 = 0.0;
          for (pid_t p : pids) wc0 += cpuOf(p);
          const double lc0 = processCpuSeconds(), cs0 = contextSwitches();
          auto t0 = Clock::now();
          const auto [call0, work0] = dds[i]->callAndWorkerSeconds();
          const long calls0 = dds[i]->calls();
          LiftedModel md;
          try {
            md = identifyLiftedModel(problem, *dds[i]);
          } catch (const std::exception& e) {
            std::fprintf(stderr, "bench_learner: DDS H identification (%d workers): %s\n",
                         case_n[i], e.what());
            ok = false;
            break;
          }
          dds_w[i] = since(t0);
          const double lc1 = processCpuSeconds(), cs1 = contextSwitches();
          double wc1 = 0.0;
          for (pid_t p : pids) wc1 += cpuOf(p);
          const auto [call1, work1] = dds[i]->callAndWorkerSeconds();
          const double calls = static_cast<double>(dds[i]->calls() - calls0);
          const double ic0 = processCpuSeconds();
          t0 = Clock::now();
          const LiftedModel mi = identifyLiftedModel(problem, *ip[i]);
          ip_w[i] = since(t0);
          if (round < 0) continue;
          s[i].learner_cpu += lc1 - lc0;
          s[i].learner_cs += cs1 - cs0;
          s[i].workers_cpu += wc1 - wc0;
          s[i].ip_cpu += processCpuSeconds() - ic0;
          if (h_first_dds.H.size() == 0) {
            h_first_dds = md;
            h_ip = mi;
            max_dds_ip = (md.H - mi.H).cwiseAbs().maxCoeff();
          }
          h_identical = h_identical && md.H == h_first_dds.H && md.d == h_first_dds.d &&
                        mi.H == h_ip.H && mi.d == h_ip.d;
          const DdsEpisodicPlant::BatchTiming bt = dds[i]->lastBatchTiming();
          Samples& si = s[i];
          si.max_busy.push_back(*std::max_element(bt.busy_s.begin(), bt.busy_s.end()));
          si.most_episodes.push_back(*std::max_element(bt.episodes.begin(), bt.episodes.end()));
          si.start.push_back(*std::max_element(bt.first_send_s.begin(), bt.first_send_s.end()));
          si.tail.push_back(bt.wall_s -
                            *std::max_element(bt.last_reply_s.begin(), bt.last_reply_s.end()));
          si.gap_per_call.push_back(calls > 0 ? 1e3 * ((call1 - call0) - (work1 - work0)) / calls
                                              : NAN);
          si.handler_per_episode.push_back(1e3 * (work1 - work0) / episodes);
        }
        if (round < 0 || !ok) continue;
        for (std::size_t i = 0; i < m; ++i) {
          s[i].dds_wall.push_back(dds_w[i]);
          s[i].ip_wall.push_back(ip_w[i]);
          s[i].dds_speedup.push_back(dds_w[case_first[i]] / dds_w[i]);
          s[i].ip_speedup.push_back(ip_w[case_first[i]] / ip_w[i]);
        }
      }
      if (ok) {
        std::printf(
            "\nH identification alone (%d episodes), %d rounds after a warm-up, DDS: d requests"
            " in flight per worker, the same %d worker process(es) throughout; in process: n "
            "threads; order of n rotated per round. Speed-up = wall(n = %d) / wall(n) of the same "
            "round; median [quartiles]\n",
            episodes, opt.repeat, n_max, opt.workers.front());
        std::printf("%2s %3s %26s %22s %26s %22s %9s\n", "d", "n", "DDS wall ms", "DDS speed-up",
                    "in-process wall ms", "in-process speed-up", "DDS/ip");
        for (std::size_t i = 0; i < m; ++i) {
          const Quartiles dw = quartiles(s[i].dds_wall), iw = quartiles(s[i].ip_wall),
                          ds = quartiles(s[i].dds_speedup), is = quartiles(s[i].ip_speedup);
          std::printf(
              "%2d %3d %7.1f [%6.1f, %6.1f] %6.2f [%5.2f, %5.2f] %7.1f [%6.1f, %6.1f] %6.2f "
              "[%5.2f, "
              "%5.2f] %9.2f\n",
              case_depth[i], case_n[i], 1e3 * dw.med, 1e3 * dw.q1, 1e3 * dw.q3, ds.med, ds.q1,
              ds.q3, 1e3 * iw.med, 1e3 * iw.q1, 1e3 * iw.q3, is.med, is.q1, is.q3, dw.med / iw.med);
        }
        std::printf(
            "\nwhere the DDS batch's time goes (medians over the rounds, ms): handler = worker's "
            "simulation per episode; busiest = the busiest worker's handler time summed (its "
            "episodes); CPU per episode (learner process, all workers, in process: summed over "
            "the rounds); start = latest first request sent after the batch began; tail = batch "
            "end after the last reply; gap = learner call time - handler time per call (with "
            "more than one in flight it includes the wait behind the worker's other request); "
            "bound = the speed-up over 1 worker that the CPU allows: 19 c_w / max(ceil(19 / n) "
            "c_w, 19 (c_w + c_l) / cores), c_w / c_l the workers' / learner's CPU per episode "
            "(the learner overlaps on a free core with 1 worker); learner_cs = the learner "
            "process's context switches per episode\n");
        std::printf("%2s %3s %8s %8s %8s %8s %6s %6s %8s %12s %12s %10s %6s %11s\n", "d", "n",
                    "wall", "handler", "busiest", "episodes", "start", "tail", "gap/call",
                    "learner_cpu", "workers_cpu", "ip_cpu", "bound", "learner_cs");
        const double cores = std::max(1u, std::thread::hardware_concurrency());
        // CPU per episode (ms), summed over the rounds: the learner process, all workers, and
        // the in-process plant with as many threads.
        const double per_ep = 1e3 / (static_cast<double>(opt.repeat) * episodes);
        for (std::size_t i = 0; i < m; ++i) {
          const double cw = per_ep * s[i].workers_cpu, cl = per_ep * s[i].learner_cpu;
          const double per_worker = std::ceil(static_cast<double>(episodes) / case_n[i]);
          const double bound =
              episodes * cw / std::max(per_worker * cw, episodes * (cw + cl) / cores);
          std::printf(
              "%2d %3d %8.2f %8.3f %8.2f %8.0f %6.3f %6.3f %8.3f %12.3f %12.3f %10.3f %6.2f "
              "%11.2f\n",
              case_depth[i], case_n[i], 1e3 * quantile(s[i].dds_wall, 0.5),
              quantile(s[i].handler_per_episode, 0.5), 1e3 * quantile(s[i].max_busy, 0.5),
              quantile(s[i].most_episodes, 0.5), 1e3 * quantile(s[i].start, 0.5),
              1e3 * quantile(s[i].tail, 0.5), quantile(s[i].gap_per_call, 0.5), cl, cw,
              per_ep * s[i].ip_cpu, bound, 1e-3 * per_ep * s[i].learner_cs);
        }
        std::printf(
            "H identical for every worker count (DDS) and thread count (in process): %s; max "
            "|H_DDS - H_in-process| %.3g\n",
            h_identical ? "yes" : "NO", max_dds_ip);
        ok = h_identical;
      }
    }
  }
  for (pid_t p : pids) kill(p, SIGTERM);
  for (pid_t p : pids) pronk::testing::waitExit(p, std::chrono::seconds(15));
  return ok;
}

}  // namespace pronk::learner::bench
