// bench_planner: median / min / max wall time of 5 cold solves of each case,
// the callback (function + derivative evaluation) share, and the time of a
// warm-started 26-point theta sweep in this process (one core).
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
}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : PRONK_PLANNER_CONFIG_DIR;
  const int reps = 5;
  for (const std::string c : {"elastic", "stiff"}) {
    const PlannerConfig cfg = loadPlannerConfig(dir + "/" + c + ".yaml");
    std::vector<double> wall, cpu;
    double cb = 0, hess = 0, ipopt = 0;
    int it = 0;
    bool ok = true;
    double cot = 0;
    for (int r = 0; r < reps; ++r) {
      const double c0 = cpuSeconds();
      const SolveResult res = solvePlan(cfg);
      cpu.push_back(cpuSeconds() - c0);
      ok = ok && res.success;
      wall.push_back(res.timing.total_s);
      cb += res.timing.callbacks_s();
      hess += res.timing.eval_hess_s;
      ipopt += res.timing.ipopt_s();
      it = res.plan.solver.iterations;
      cot = res.plan.cot;
    }
    std::sort(wall.begin(), wall.end());
    std::sort(cpu.begin(), cpu.end());
    double total = 0;
    for (double w : wall) total += w;
    std::printf(
        "%-8s solves=%d all_converged=%d cot=%.4f iterations=%d wall_s median=%.3f min=%.3f "
        "max=%.3f cpu_s median=%.3f | callbacks %.0f%% (hessian %.0f%%), ipopt+mumps %.0f%%\n",
        c.c_str(), reps, ok ? 1 : 0, cot, it, wall[reps / 2], wall.front(), wall.back(),
        cpu[reps / 2], 100 * cb / total, 100 * hess / total, 100 * ipopt / total);
  }
  // Sequential warm-started sweep 5:30:1 deg (elastic), one process.
  PlannerConfig cfg = loadPlannerConfig(dir + "/elastic.yaml");
  const auto t0 = std::chrono::steady_clock::now();
  const double sc0 = cpuSeconds();
  std::optional<pronk::Plan> prev;
  int converged = 0;
  for (int d = 5; d <= 30; ++d) {
    cfg.model.theta_virt_rad = d * M_PI / 180.0;
    const SolveResult r = solvePlan(cfg, prev ? &*prev : nullptr);
    if (r.success) {
      ++converged;
      prev = r.plan;
    }
  }
  const double sweep = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "sweep    points=26 converged=%d total_wall_s=%.2f cpu_s=%.2f (one process, "
      "warm-started; pronk-plan --sweep uses 2 processes)\n",
      converged, sweep, cpuSeconds() - sc0);
  return 0;
}
