// sim_convergence: tolerance study for docs/sim.md. Runs the open-loop stride
// (synthetic plan or --plan) at the configured tolerances and with rtol and
// all atol tightened 10x and 100x, and prints the outputs at the plan's time
// instances (nodes 75, 100, N) and their differences.
//   sim_convergence [--config FILE] [--plan plan.json] [--trace]
// --trace: per trajectory sample, the difference between the configured and the 100x
// tighter run (pitch rate, largest joint angle / rate) and the contact flags, to see
// where along the stride the error builds up.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "../bench/synthetic.hpp"
#include "pronk/common/cli.hpp"
#include "pronk/sim/episode.hpp"

using namespace pronk;
using namespace pronk::sim;

int main(int argc, char** argv) {
  std::string config_file = std::string(PRONK_SIM_SOURCE_DIR) + "/config/default.yaml";
  std::string plan_file;
  bool trace = false;
  CLI::App app{"Convergence of one stride as the integrator tolerances shrink.", "sim_convergence"};
  app.add_option("--config", config_file, "sim config YAML")->check(CLI::ExistingFile);
  app.add_option("--plan", plan_file, "plan.json (default: a synthetic pronk stride)");
  app.add_flag("--trace", trace, "print the per-tolerance trace");
  if (auto rc = pronk::cli::parse(app, argc, argv)) return *rc;
  try {
    const SimConfig base = loadSimConfig(config_file);
    const Plan plan = plan_file.empty() ? syntheticPronkPlan() : readPlanFile(plan_file);
    EpisodeRequest req =
        Simulator::requestFromPlan(plan, {75, 100, plan.N}, plan.strideTime() - plan.t[0]);
    req.kp = base.kp_default;
    req.kd = base.kd_default;
    std::vector<EpisodeResult> results;
    const double factors[] = {1.0, 0.1, 0.01};
    for (double f : factors) {
      SimConfig c = base;
      c.integrator.rtol *= f;
      c.integrator.atol_position_m *= f;
      c.integrator.atol_quaternion *= f;
      c.integrator.atol_velocity *= f;
      c.integrator.atol_energy_J *= f;
      c.integrator.fixed_step_s *= f;
      c.integrator.stance_step_s *= f;  // fixed_step: the step is the tolerance
      Simulator sim(c);
      const auto t0 = std::chrono::steady_clock::now();
      results.push_back(sim.run(req));
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const EpisodeResult& r = results.back();
      std::printf(
          "tolerances x%-5g rtol %.0e step %.0e: status %s, steps %ld, rhs %ld, jac %ld, wall %.3f "
          "s, E %.4f "
          "J, CoT %.4f, TD %.5f s, TO %.5f s\n",
          f, c.integrator.rtol, c.integrator.fixed_step_s, toString(r.status), r.steps, r.rhs_evals,
          r.jacobian_evals, wall, r.energy_J, r.cot,
          r.touchdown_times_s.empty() ? -1.0 : r.touchdown_times_s[0],
          r.takeoff_times_s.empty() ? -1.0 : r.takeoff_times_s[0]);
      for (const auto& o : r.outputs)
        std::printf("    [% .6f % .6f % .6f % .6f % .6f % .6f]\n", o[0], o[1], o[2], o[3], o[4],
                    o[5]);
    }
    const char* names[6] = {"x", "z", "pitch", "xd", "zd", "pitch_rate"};
    for (int a = 0; a < 2; ++a) {
      std::printf("max |outputs(x%g) - outputs(x%g)| per output:", factors[a], factors[a + 1]);
      double mae = 0.0;
      for (int k = 0; k < 6; ++k) {
        double d = 0.0;
        for (std::size_t i = 0; i < results[a].outputs.size(); ++i)
          d = std::max(d, std::abs(results[a].outputs[i][k] - results[a + 1].outputs[i][k]));
        std::printf(" %s %.2e", names[k], d);
      }
      if (results[a].outputs.size() == results[a + 1].outputs.size() && !results[a].outputs.empty())
        mae = meanAbsoluteError(results[a + 1].outputs, results[a].outputs);
      std::printf("  | Eq.29 MAE between them %.2e | dE %.2e J\n", mae,
                  std::abs(results[a].energy_J - results[a + 1].energy_J));
    }
    if (trace) {
      const auto& ta = results[0].trajectory;
      const auto& tb = results[2].trajectory;
      std::printf("trace: t_s contacts | d pitch_rate | max d q (joint) | max d qd (joint)\n");
      for (std::size_t i = 0; i < ta.size() && i < tb.size(); ++i) {
        double dq = 0.0, dqd = 0.0;
        int jq = 0, jqd = 0;
        for (int j = 0; j < kNumJoints; ++j) {
          if (std::abs(ta[i].q[j] - tb[i].q[j]) > dq)
            dq = std::abs(ta[i].q[j] - tb[i].q[j]), jq = j;
          if (std::abs(ta[i].qd[j] - tb[i].qd[j]) > dqd)
            dqd = std::abs(ta[i].qd[j] - tb[i].qd[j]), jqd = j;
        }
        // Joints past a stop in the reference run.
        int stops = 0;
        for (int j = 0; j < kNumJoints; ++j) {
          const int type = j % kJointsPerLeg;
          if (tb[i].q[j] < base.joints.q_min_rad[type] || tb[i].q[j] > base.joints.q_max_rad[type])
            ++stops;
        }
        std::printf("  %.4f %d%d%d%d stops %d | % .3e | %.3e (%d) | %.3e (%d) q %.3f\n", ta[i].t_s,
                    ta[i].contact[0], ta[i].contact[1], ta[i].contact[2], ta[i].contact[3], stops,
                    ta[i].sagittal[5] - tb[i].sagittal[5], dq, jq, dqd, jqd, tb[i].q[jqd]);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_convergence: %s\n", e.what());
    return 2;
  }
  return 0;
}
