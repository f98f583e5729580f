// bench_planner: the planner's speed figures, in this process on one core.
//   cold   3 cold solves per case (elastic, stiff): CPU and wall median, iterations
//   warm   re-plan at theta_virt + 1 deg after a cold 13 deg solve, from the primal-dual
//          solver state (what pronk-planner's worker does) and from the plan's primal only
//   sweep  the `pronk-plan --sweep 5:30:1` default strategy (two continuation chains, up and
//          down, lowest CoT per angle) run here one chain after the other; pronk-plan runs the
//          chains in two processes, so its wall time is about the larger chain's CPU time
// CPU time (CLOCK_PROCESS_CPUTIME_ID) is the figure to compare on a loaded machine.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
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
  return v[v.size() / 2];
}

struct Chain {
  std::vector<SolveResult> results;
  double cpu_s = 0.0;
};

/// First angle cold, each next one warm-started from the previous converged point.
Chain runChain(PlannerConfig cfg, const std::vector<int>& degrees) {
  Chain c;
  const double c0 = cpuSeconds();
  std::optional<SolveResult> prev;
  for (int d : degrees) {
    cfg.model.theta_virt_rad = d * M_PI / 180.0;
    SolveResult r = prev ? solvePlan(cfg, *prev) : solvePlan(cfg);
    if (r.success) prev = r;
    c.results.push_back(std::move(r));
  }
  c.cpu_s = cpuSeconds() - c0;
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : PRONK_PLANNER_CONFIG_DIR;
  const int reps = 3;
  for (const std::string c : {"elastic", "stiff"}) {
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
        "wall_s median=%.3f (callbacks %.0f%% of wall)\n",
        c.c_str(), reps, ok ? 1 : 0, last.plan.cot, last.plan.solver.iterations, median(cpu),
        median(wall), 100.0 * last.timing.callbacks_s() / last.timing.total_s);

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

  // The pronk-plan --sweep 5:30:1 default: two chains, lowest CoT per angle.
  const PlannerConfig cfg = loadPlannerConfig(dir + "/elastic.yaml");
  std::vector<int> up, down;
  for (int d = 5; d <= 30; ++d) up.push_back(d);
  down.assign(up.rbegin(), up.rend());
  const auto t0 = std::chrono::steady_clock::now();
  const Chain a = runChain(cfg, up);
  const Chain b = runChain(cfg, down);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int converged = 0, iterations = 0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < up.size(); ++i) {
    const SolveResult& ra = a.results[i];
    const SolveResult& rb = b.results[up.size() - 1 - i];
    iterations += ra.plan.solver.iterations + rb.plan.solver.iterations;
    const SolveResult* best = nullptr;
    if (ra.success) best = &ra;
    if (rb.success && (!best || rb.plan.cot < best->plan.cot)) best = &rb;
    if (!best) continue;
    ++converged;
    const double x = up[i], y = best->plan.avg_speed_mps;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    syy += y * y;
  }
  const double n = converged;
  const double cov = sxy - sx * sy / n, vx = sxx - sx * sx / n, vy = syy - sy * sy / n;
  std::printf(
      "sweep  elastic 5:30:1 points=26 converged=%d R2=%.4f iterations=%d cpu_s up=%.2f "
      "down=%.2f total=%.2f wall_s=%.2f (one process; pronk-plan runs the two chains in two "
      "processes: wall ~ max(up, down) on 2 idle cores)\n",
      converged, cov * cov / (vx * vy), iterations, a.cpu_s, b.cpu_s, a.cpu_s + b.cpu_s, wall);
  return 0;
}
