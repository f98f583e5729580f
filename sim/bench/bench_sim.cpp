// bench_sim: real-time factor (simulated s per wall s, median of 5) of the
// full-order plant for passive standing and an open-loop pronking stride,
// with right-hand-side and Jacobian counts and a time split.
//   bench_sim [--config FILE] [--plan plan.json] [--reps N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "../bench/synthetic.hpp"
#include "pronk/common/cli.hpp"
#include "pronk/sim/episode.hpp"

using namespace pronk;
using namespace pronk::sim;

namespace {
struct Run {
  double wall_s, cpu_s, sim_s;
  EpisodeResult res;
};

Run timeOne(Simulator& sim, const EpisodeRequest& r) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  EpisodeResult res = sim.run(r);
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {wall, cpu, res.t_end_s, std::move(res)};
}

void report(const char* name, Simulator& sim, const EpisodeRequest& r, int reps) {
  std::vector<Run> runs;
  for (int i = 0; i < reps; ++i) runs.push_back(timeOne(sim, r));
  // Median by CPU time: the shared machine is loaded, wall time is noisy.
  std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.cpu_s < b.cpu_s; });
  const Run& m = runs[runs.size() / 2];
  const double per_rhs_us = 1e6 * m.cpu_s / static_cast<double>(m.res.rhs_evals);
  std::printf(
      "%-22s sim %.3f s  wall %.4f s  RTF %.1f (CPU-time RTF %.1f)  status %s  steps %ld  rhs %ld "
      "(incl. Jacobians)  Jacobians %ld  ~%.1f us/rhs  clamped %ld\n",
      name, m.sim_s, m.wall_s, m.sim_s / m.wall_s, m.sim_s / std::max(m.cpu_s, 1e-9),
      toString(m.res.status), m.res.steps, m.res.rhs_evals, m.res.jacobian_evals, per_rhs_us,
      m.res.clamped_torque_evals);
  if (!m.res.reason.empty()) std::printf("  reason: %s\n", m.res.reason.c_str());
}
}  // namespace

int main(int argc, char** argv) {
  std::string config_file = std::string(PRONK_SIM_SOURCE_DIR) + "/config/default.yaml";
  std::string plan_file;
  int reps = 5;
  double rtol = -1, max_step = -1;
  CLI::App app{"Sim speed: median wall / CPU time of episodes on the default plant.", "bench_sim"};
  app.add_option("--config", config_file, "sim config YAML")->check(CLI::ExistingFile);
  app.add_option("--plan", plan_file, "plan.json (default: a synthetic pronk stride)");
  app.add_option("--reps", reps, "repetitions per case")->check(pronk::cli::intRange(1, 1000));
  app.add_option("--rtol", rtol, "integrator.rtol override")->check(pronk::cli::positiveUpTo(1));
  app.add_option("--max-step", max_step, "integrator.max_step_s override [s]")
      ->check(pronk::cli::positiveUpTo(1));
  if (auto rc = pronk::cli::parse(app, argc, argv)) return *rc;
  try {
    SimConfig cfg = loadSimConfig(config_file);
    if (rtol > 0) cfg.integrator.rtol = rtol;
    if (max_step > 0) cfg.integrator.max_step_s = max_step;
    Simulator sim(cfg);
    std::printf("bench_sim: config %s, %d states, median of %d\n", config_file.c_str(),
                sim.numStates(), reps);
    EpisodeRequest stand;
    stand.initial = {0.0, 0.321, 0.0, 0.0, 0.0, 0.0};
    stand.duration_s = 2.0;
    stand.kp = cfg.kp_default;
    stand.kd = cfg.kd_default;
    report("passive standing 2 s", sim, stand, reps);

    const Plan plan = plan_file.empty() ? syntheticPronkPlan() : readPlanFile(plan_file);
    EpisodeRequest stride =
        Simulator::requestFromPlan(plan, {75, 100, plan.N}, plan.strideTime() - plan.t[0]);
    stride.kp = cfg.kp_default;
    stride.kd = cfg.kd_default;
    report("open-loop pronk stride", sim, stride, reps);
    EpisodeRequest stride_nosample = stride;
    stride_nosample.sample_rate_hz = 0.0;
    report("  same, no samples", sim, stride_nosample, reps);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_sim: %s\n", e.what());
    return 2;
  }
  return 0;
}
