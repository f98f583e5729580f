// bench_learner: wall time of H identification (serial vs thread-parallel
// simulators) and of a full episodic learning run on pronk::sim.
//
//   bench_learner [--plan plan.json] [--iterations 150] [--workers 2] [--repeat 1]
//                 [--sim-config FILE] [--write-plan FILE]
//
// Without --plan it uses a "reachable" plan: an open-loop push-off stride whose
// reference is the sim's own response to its torques, with the plan torques
// then scaled by 0.85 (so the open loop misses the reference and learning has
// to recover it). --write-plan saves that plan (pronk.plan/1) and exits.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "pronk/common/plan.hpp"
#include "pronk/ilc/learning.hpp"
#include "pronk/ilc/sim_plant.hpp"

namespace {

using namespace pronk;
using namespace pronk::ilc;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Plan reachablePlan(sim::Simulator& sim) {
  Plan p;
  p.case_name = "reachable";
  p.N = 150;
  p.n_td = 50;
  p.n_to = 100;
  p.h = 0.4 / 150;
  p.params.k_Nm_per_rad = {100, 100, 100, 100};
  p.params.theta0_rad = {M_PI / 4, -M_PI / 2, M_PI / 4, -M_PI / 2};
  for (int k = 0; k <= p.N; ++k) p.t.push_back(k * p.h);
  for (int k = 0; k < p.N; ++k) {
    const bool stance = k >= p.n_td && k < p.n_to;
    p.u.push_back(stance ? SagittalInput{-6.0, 14.0, -6.0, 14.0} : SagittalInput{0, 0, 0, 0});
  }
  sim::EpisodeRequest req;
  req.initial = {0.0, 0.36, 0.0, 0.4, 0.0, 0.0};
  req.feedforward.nominal_dt_s = p.h;
  req.feedforward.nominal_Nm.assign(p.u.begin(), p.u.end());
  req.duration_s = p.t.back();
  req.output_times_s = p.t;
  const sim::EpisodeResult r = sim.run(req);
  if (r.status != sim::Status::kOk || r.outputs.size() != p.t.size()) {
    std::fprintf(stderr, "reference episode failed: %s\n", r.reason.c_str());
    std::exit(1);
  }
  p.x = r.outputs;
  p.joint_angles.assign(p.t.size(), std::nullopt);
  p.energy_J = r.energy_J;
  p.distance_m = r.distance_m;
  p.cot = r.cot;
  p.avg_speed_mps = r.distance_m / p.t.back();
  p.solver.status = "sim_reference";
  for (auto& u : p.u)
    for (double& v : u) v *= 0.85;
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  std::string plan_file, write_plan,
      sim_cfg_file = std::string(PRONK_SOURCE_DIR) + "/sim/config/default.yaml";
  int iterations = 150,
      workers = static_cast<int>(std::max(2u, std::thread::hardware_concurrency()));
  int repeat = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s: missing value\n", f.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (f == "--plan")
      plan_file = val();
    else if (f == "--iterations")
      iterations = std::atoi(val().c_str());
    else if (f == "--workers")
      workers = std::atoi(val().c_str());
    else if (f == "--repeat")
      repeat = std::atoi(val().c_str());
    else if (f == "--sim-config")
      sim_cfg_file = val();
    else if (f == "--write-plan")
      write_plan = val();
    else {
      std::fprintf(stderr, "unknown argument %s\n", f.c_str());
      return 2;
    }
  }
  if (iterations < 1 || workers < 1 || repeat < 1) {
    std::fprintf(stderr, "--iterations, --workers, --repeat must be >= 1\n");
    return 2;
  }
  try {
    const sim::SimConfig cfg = sim::loadSimConfig(sim_cfg_file);
    SimEpisodicPlant serial(cfg);
    const Plan plan =
        plan_file.empty() ? reachablePlan(serial.simulator()) : readPlanFile(plan_file);
    if (!write_plan.empty()) {
      writePlanFile(plan, write_plan);
      std::printf("wrote %s\n", write_plan.c_str());
      return 0;
    }
    const FilcProblem problem(plan, FilcConfig{});
    std::printf("plan '%s': stride %.3f s, %d basis columns, %u hardware threads\n",
                plan.case_name.c_str(), plan.strideTime(), problem.numColumns(),
                std::thread::hardware_concurrency());
    for (int rep = 0; rep < repeat; ++rep) {
      auto t0 = Clock::now();
      const LiftedModel m1 = identifyLiftedModel(problem, serial);
      const double t_serial = since(t0);
      auto par = makeSimEpisodicPlant(cfg, workers);
      t0 = Clock::now();
      const LiftedModel m2 = identifyLiftedModel(problem, *par);
      const double t_par = since(t0);
      std::printf(
          "H identification (%d episodes): serial %.3f s (%.1f ms/episode), %d threads %.3f s, "
          "speed-up %.2fx, "
          "identical %s\n",
          m1.episodes, t_serial, 1e3 * t_serial / m1.episodes, workers, t_par, t_serial / t_par,
          (m1.H == m2.H && m1.d == m2.d) ? "yes" : "NO");
      EpisodicOptions opt;
      opt.iterations = iterations;
      opt.record_final_trajectory = false;
      t0 = Clock::now();
      const EpisodicOutcome out = runEpisodic(problem, m2, serial, opt, t_par);
      const double t_learn = since(t0);
      std::printf(
          "learning %zu iterations: %.3f s (%.1f ms/iteration); total incl. parallel H %.3f s; "
          "mae %.3e -> %.3e, status %s\n",
          out.history.size(), t_learn, 1e3 * t_learn / out.history.size(), t_learn + t_par,
          out.history.front().mae, out.history.back().mae, toString(out.status).c_str());
      std::printf("sim rhs evaluations (serial plant, cumulative): %ld\n", serial.rhsEvals());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_learner: %s\n", e.what());
    return 1;
  }
  return 0;
}
