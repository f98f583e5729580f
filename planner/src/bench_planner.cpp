// bench_planner: the planner's speed figures, in this process on one core.
//   cold   3 cold solves per case (elastic, stiff): CPU and wall median, iterations
//   warm   re-plan at theta_virt + 1 deg after a cold 13 deg solve, from the primal-dual
//          solver state (what pronk-planner's worker does) and from the plan's primal only;
//          then the primal-dual re-plan +1 deg after cold solves at 9, 13, 17, 21 deg (median)
//   sweep  the `pronk-plan --sweep 5:30:1` default strategy (cold seeds at every second angle,
//          split alternately into two halves, each propagated by continuation with solveSweep;
//          lowest CoT per angle) run here one half after the other; pronk-plan runs the halves
//          in two processes, so its wall time is about the larger half's CPU time
// Usage: bench_planner [CONFIG_DIR] [all|solves|sweep] ("solves" = cold + warm only).
// CPU time (CLOCK_PROCESS_CPUTIME_ID) is the figure to compare on a loaded machine.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "pronk/planner/config.hpp"
#include "pronk/planner/planner.hpp"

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

struct Half {
  std::vector<SolveResult> best;
  double cpu_s = 0.0;
  int iterations = 0;
  int solves = 0;
  // Where the sweep's iterations go: cold seeds, continuation steps that became the best at
  // their angle, and steps that did not (converged higher, or failed).
  int cold_solves = 0, cold_iterations = 0;
  int kept_steps = 0, kept_iterations = 0;
  int dropped_steps = 0, dropped_iterations = 0, failed_steps = 0;
};

void count(const SweepSolve& s, void* user) {
  auto* h = static_cast<Half*>(user);
  const int it = s.result->plan.solver.iterations;
  h->iterations += it;
  ++h->solves;
  if (s.cold) {
    ++h->cold_solves;
    h->cold_iterations += it;
  } else if (s.improved) {
    ++h->kept_steps;
    h->kept_iterations += it;
  } else {
    ++h->dropped_steps;
    h->dropped_iterations += it;
    if (!s.result->success) ++h->failed_steps;
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : PRONK_PLANNER_CONFIG_DIR;
  // Optional second argument: "solves" (cold + warm only) or "sweep" (sweep only).
  const std::string what = argc > 2 ? argv[2] : "all";
  if (what != "all" && what != "solves" && what != "sweep") {
    std::fprintf(stderr, "usage: bench_planner [CONFIG_DIR] [all|solves|sweep]\n");
    return 2;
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
  // The pronk-plan --sweep 5:30:1 default: seeds at every second angle and the last, split
  // alternately over two halves; lowest CoT per angle over the halves.
  const PlannerConfig cfg = loadPlannerConfig(dir + "/elastic.yaml");
  std::vector<double> rad;
  for (int d = 5; d <= 30; ++d) rad.push_back(d * M_PI / 180.0);
  const int n = static_cast<int>(rad.size());
  std::vector<int> seeds;
  for (int i = 0; i < n; i += 2) seeds.push_back(i);
  if (seeds.back() != n - 1) seeds.push_back(n - 1);
  std::vector<int> sa, sb;
  for (std::size_t k = 0; k < seeds.size(); ++k) (k % 2 ? sb : sa).push_back(seeds[k]);
  const auto t0 = std::chrono::steady_clock::now();
  Half a, b;
  double c0 = cpuSeconds();
  a.best = solveSweep(cfg, rad, sa, count, &a);
  a.cpu_s = cpuSeconds() - c0;
  c0 = cpuSeconds();
  b.best = solveSweep(cfg, rad, sb, count, &b);
  b.cpu_s = cpuSeconds() - c0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int converged = 0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (int i = 0; i < n; ++i) {
    const SolveResult* best = nullptr;
    if (a.best[i].success) best = &a.best[i];
    if (b.best[i].success && (!best || b.best[i].plan.cot < best->plan.cot)) best = &b.best[i];
    if (!best) continue;
    ++converged;
    const double x = 5 + i, y = best->plan.avg_speed_mps;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    syy += y * y;
  }
  const double m = converged;
  const double cov = sxy - sx * sy / m, vx = sxx - sx * sx / m, vy = syy - sy * sy / m;
  std::printf(
      "sweep  elastic 5:30:1 points=26 converged=%d R2=%.4f solves=%d iterations=%d cpu_s "
      "half_a=%.2f half_b=%.2f total=%.2f wall_s=%.2f (one process; pronk-plan runs the halves in "
      "two processes: wall ~ max(half_a, half_b) on 2 idle cores)\n",
      converged, cov * cov / (vx * vy), a.solves + b.solves, a.iterations + b.iterations, a.cpu_s,
      b.cpu_s, a.cpu_s + b.cpu_s, wall);
  const double it_all = a.iterations + b.iterations;
  std::printf(
      "sweep  where: cold seeds %d solves / %d iterations | continuation kept %d steps / %d "
      "iterations | not kept %d steps (%d failed) / %d iterations | cpu_ms per iteration %.2f\n",
      a.cold_solves + b.cold_solves, a.cold_iterations + b.cold_iterations,
      a.kept_steps + b.kept_steps, a.kept_iterations + b.kept_iterations,
      a.dropped_steps + b.dropped_steps, a.failed_steps + b.failed_steps,
      a.dropped_iterations + b.dropped_iterations, 1e3 * (a.cpu_s + b.cpu_s) / it_all);
  return 0;
}
