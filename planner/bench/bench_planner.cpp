// bench_planner: the planner's speed figures, in this process on one core.
//   cold   3 cold solves per case (elastic, stiff): CPU and wall median, iterations
//   warm   re-plan at theta_virt + 1 deg after a cold 13 deg solve, from the primal-dual
//          solver state (what pronk-planner's worker does) and from the plan's primal only;
//          then the primal-dual re-plan +1 deg after cold solves at 9, 13, 17, 21 deg (median)
//   sweep  the `pronk-plan --sweep 5:30:1` default strategy (searchSweep with elastic.yaml's
//          `sweep` section: cold seeds, seed groups, continuation, lowest CoT per angle, each
//          distinct solve once) in this process, or with --fork in 2 processes as pronk-plan
//          --jobs 2 (same plans). "critical" CPU = per phase the busiest process's CPU, summed:
//          the wall time on idle cores. --seed-every/--workers/--step-max-iter/--no-share try
//          other strategies; --csv writes the per-angle result for compare_sweeps.py; --trace
//          appends every solve; --all-chains runs every chain from every cold seed instead (the
//          table planner/scripts/plan_chains.py chooses the "chains" search from).
// Usage: bench_planner [CONFIG_DIR] [all|solves|sweep] [sweep flags] ("solves" = cold + warm
// only; flags and errors as every pronk executable, pronk/common/cli.hpp; --help lists them).
// CPU time (CLOCK_PROCESS_CPUTIME_ID) is the figure to compare on a loaded machine.
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "pronk/common/cli.hpp"
#include "pronk/planner/config.hpp"
#include "pronk/planner/planner.hpp"
#include "pronk/planner/sweep.hpp"

#ifndef PRONK_PLANNER_CONFIG_DIR
#define PRONK_PLANNER_CONFIG_DIR "planner/config"
#endif

using namespace pronk::planner;

namespace {

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

// Every chain of the sweep's rule: from a cold solve at each angle, continuation steps up to
// the last angle and down to the first (stopping at a failed step), each solve a --trace line.
// Every path searchSweep can take is one of these, so the file replays any seed choice offline.
// Two forked processes (seeds alternately).
int allChains(const PlannerConfig& cfg, const std::vector<double>& rad, const std::string& trace) {
  const int n = static_cast<int>(rad.size());
  auto config = [&](int i) {
    PlannerConfig c = cfg;
    c.model.theta_virt_rad = rad[i];
    return c;
  };
  auto line = [&](const std::string& key, int i, const SolveResult& r) {
    std::FILE* f = std::fopen(trace.c_str(), "a");
    if (f == nullptr) return;
    std::fprintf(f, "%s,%.6g,%d,%.9g,%.9g,%d\n", key.c_str(), rad[i] * 180.0 / M_PI,
                 r.success ? 1 : 0, r.plan.cot, r.plan.avg_speed_mps, r.plan.solver.iterations);
    std::fclose(f);
  };
  std::vector<pid_t> pids;
  for (int p = 0; p < 2; ++p) {
    const pid_t pid = ::fork();
    if (pid < 0) return 1;
    if (pid > 0) {
      pids.push_back(pid);
      continue;
    }
    for (int s = p; s < n; s += 2) {
      const SolveResult c = solvePlan(config(s));
      line("c" + std::to_string(s), s, c);
      for (const int dir : {+1, -1}) {
        if (!c.success) break;
        SolveResult prev = c;
        std::string key = "c" + std::to_string(s);
        for (int j = s + dir; j >= 0 && j < n; j += dir) {
          SolveResult r = solvePlan(config(j), prev);
          key += ">" + std::to_string(j);
          line(key, j, r);
          if (!r.success) break;
          prev = std::move(r);
        }
      }
    }
    _exit(0);
  }
  int rc = 0;
  for (pid_t pid : pids) {
    int st = 0;
    if (waitpid(pid, &st, 0) != pid || !WIFEXITED(st) || WEXITSTATUS(st) != 0) rc = 1;
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The planner's speed figures: cold solves, warm re-plans, the 5:30:1 sweep.",
               "bench_planner"};
  std::string dir = PRONK_PLANNER_CONFIG_DIR;
  std::string what = "all";
  app.add_option("config_dir", dir, "folder of elastic.yaml and stiff.yaml")
      ->check(CLI::ExistingDirectory);
  app.add_option("what", what, "all, solves (cold + warm only) or sweep (sweep only)")
      ->check(CLI::IsMember({"all", "solves", "sweep"}));
  // Sweep strategy overrides (default: elastic.yaml's `sweep` section and SweepOptions').
  std::vector<int> seed_every, workers;
  int step_max_iter = -1;
  bool fork = false;
  std::string csv;
  app.add_option("--seed-every", seed_every, "sweep: seed_every list, e.g. 2,1,5")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  app.add_option("--workers", workers, "sweep: workers list, e.g. 2,2,1")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  app.add_option("--step-max-iter", step_max_iter,
                 "sweep: iteration cap of a continuation step (0: solvePlan's fallbacks)")
      ->check(pronk::cli::intRange(0, 3000));
  app.add_flag("--fork", fork, "sweep: run the workers in 2 processes at once (as pronk-plan)");
  bool apart = false;
  app.add_flag("--no-share", apart, "sweep: every seed group solves on its own (no SolveCache)");
  app.add_option("--csv", csv,
                 "sweep: write theta_deg,avg_speed_mps,cot,status,iterations,wall_s,path");
  std::string trace;
  bool all_chains = false;
  app.add_flag("--all-chains", all_chains,
               "sweep: instead of the search, every chain from every cold solve (to --trace)");
  app.add_option("--trace", trace,
                 "sweep: append every solve run (path,theta_deg,ok,cot,speed,iterations)");
  if (auto rc = pronk::cli::parse(app, argc, argv)) return *rc;
  if (seed_every.size() != workers.size()) {
    return pronk::cli::report(app, "--seed-every and --workers need the same number of entries");
  }
  const int reps = 3;
  for (const std::string c : {"elastic", "stiff"}) {
    if (what == "sweep") break;
    const PlannerConfig cfg = loadPlannerConfig(dir + "/" + c + ".yaml");
    std::vector<double> wall, cpu;
    bool ok = true;
    SolveResult last;
    for (int r = 0; r < reps; ++r) {
      const double c0 = cpuSeconds();
      last = solvePlan(cfg);
      cpu.push_back(cpuSeconds() - c0);
      wall.push_back(last.timing.total_s);
      ok = ok && last.success;
    }
    std::printf(
        "cold   %-8s solves=%d all_converged=%d cot=%.5f iterations=%d cpu_s median=%.3f "
        "wall_s median=%.3f (callbacks %.0f%% of wall) cpu_ms per iteration %.2f\n",
        c.c_str(), reps, ok ? 1 : 0, last.plan.cot, last.plan.solver.iterations, median(cpu),
        median(wall), 100.0 * last.timing.callbacks_s() / last.timing.total_s,
        1e3 * median(cpu) / last.plan.solver.iterations);

    // Re-plan at +1 deg after the 13 deg solve (the service's warm path).
    PlannerConfig next = cfg;
    next.model.theta_virt_rad += M_PI / 180.0;
    std::vector<double> wcpu, pcpu;
    SolveResult w, p;
    for (int r = 0; r < reps; ++r) {
      double c0 = cpuSeconds();
      w = solvePlan(next, last);
      wcpu.push_back(cpuSeconds() - c0);
      c0 = cpuSeconds();
      p = solvePlan(next, &last.plan);
      pcpu.push_back(cpuSeconds() - c0);
    }
    std::printf(
        "warm   %-8s +1 deg: primal-dual converged=%d iterations=%d cot=%.5f cpu_ms median=%.0f "
        "| primal only converged=%d iterations=%d cot=%.5f cpu_ms median=%.0f\n",
        c.c_str(), w.success ? 1 : 0, w.plan.solver.iterations, w.plan.cot, 1e3 * median(wcpu),
        p.success ? 1 : 0, p.plan.solver.iterations, p.plan.cot, 1e3 * median(pcpu));
  }

  if (what != "sweep") {
    // One re-plan is one sample of a path that rounding can change (15 or 25 iterations for
    // the same request after tiny changes in the derivatives): +1 deg after cold solves at
    // several angles, elastic.
    const PlannerConfig cfg = loadPlannerConfig(dir + "/elastic.yaml");
    std::vector<double> its, cpus;
    std::string each;
    for (const int deg : {9, 13, 17, 21}) {
      PlannerConfig from = cfg;
      from.model.theta_virt_rad = deg * M_PI / 180.0;
      const SolveResult base = solvePlan(from);
      PlannerConfig next = from;
      next.model.theta_virt_rad = (deg + 1) * M_PI / 180.0;
      const double c0 = cpuSeconds();
      const SolveResult w = solvePlan(next, base);
      cpus.push_back(cpuSeconds() - c0);
      its.push_back(w.plan.solver.iterations);
      char buf[96];
      std::snprintf(buf, sizeof(buf), " %d->%d:%s%d it/%.0f ms", deg, deg + 1,
                    base.success && w.success ? "" : "FAILED ", w.plan.solver.iterations,
                    1e3 * cpus.back());
      each += buf;
    }
    std::printf(
        "warm   elastic +1 deg at 4 angles (primal-dual):%s | median %.0f it, %.0f ms CPU\n",
        each.c_str(), median(its), 1e3 * median(cpus));
  }
  if (what == "solves") return 0;
  // The pronk-plan --sweep 5:30:1 default (searchSweep: seeds at every second angle and the
  // last dealt over two workers, continuation, lowest CoT per angle), the workers run
  // here one after the other: the same plans as pronk-plan's two processes.
  const PlannerConfig cfg = loadPlannerConfig(dir + "/elastic.yaml");
  std::vector<double> rad;
  for (int d = 5; d <= 30; ++d) rad.push_back(d * M_PI / 180.0);
  if (all_chains) {
    if (trace.empty()) return pronk::cli::report(app, "--all-chains needs --trace FILE");
    return allChains(cfg, rad, trace);
  }
  SweepOptions options = sweepOptions(cfg.sweep, rad);
  if (!seed_every.empty()) {
    options.chains.clear();
    options.seed_every = seed_every;
    options.workers = workers;
  }
  if (step_max_iter >= 0) options.step_max_iter = step_max_iter;
  options.fork = fork;
  options.share_solves = !apart;
  options.trace = trace;
  const auto t0 = std::chrono::steady_clock::now();
  const SweepOutcome out = searchSweep(cfg, rad, options);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int converged = 0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  std::string per_angle;
  for (std::size_t i = 0; i < rad.size(); ++i) {
    const SweepPoint& p = out.points[i];
    if (!p.best.success) continue;
    ++converged;
    const double x = 5.0 + static_cast<double>(i), y = p.best.plan.avg_speed_mps;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    syy += y * y;
    char buf[64];
    std::snprintf(buf, sizeof(buf), " %g:%.5f", x, p.best.plan.cot);
    per_angle += buf;
  }
  const double m = converged;
  const double cov = sxy - sx * sy / m, vx = sxx - sx * sx / m, vy = syy - sy * sy / m;
  const SweepCounts& c = out.counts;
  std::printf(
      "sweep  elastic 5:30:1 points=26 converged=%d R2=%.4f iterations=%d cpu_s all=%.2f "
      "critical=%.2f wall_s=%.2f (%s; critical = per phase the largest process's CPU, summed: "
      "the wall time on %d idle cores)\n",
      converged, cov * cov / (vx * vy), c.iterations(), c.worker_cpu_s, c.critical_cpu_s, wall,
      fork ? "forked processes" : "one process", fork ? options.processes : 1);
  std::printf(
      "sweep  where: cold seeds %d solves / %d iterations | continuation kept %d steps / %d "
      "iterations | not kept %d steps (%d failed) / %d iterations | shared %d solves | cpu_ms "
      "per iteration %.2f\n",
      c.cold_solves, c.cold_iterations, c.kept_steps, c.kept_iterations, c.dropped_steps,
      c.failed_steps, c.dropped_iterations, c.shared_solves, 1e3 * c.worker_cpu_s / c.iterations());
  std::printf("sweep  cot per angle:%s\n", per_angle.c_str());
  if (!csv.empty()) {
    std::FILE* f = std::fopen(csv.c_str(), "w");
    if (f == nullptr) {
      std::fprintf(stderr, "bench_planner: cannot write %s\n", csv.c_str());
      return 1;
    }
    std::fprintf(f, "theta_deg,avg_speed_mps,cot,status,iterations,wall_s,path\n");
    for (std::size_t i = 0; i < rad.size(); ++i) {
      const SweepPoint& p = out.points[i];
      std::fprintf(f, "%d,%.6f,%.6f,%s,%d,%.4f,%s\n", 5 + static_cast<int>(i),
                   p.best.plan.avg_speed_mps, p.best.plan.cot, p.best.plan.solver.status.c_str(),
                   p.iterations, p.wall_s, p.path.c_str());
    }
    std::fclose(f);
  }
  return 0;
}
