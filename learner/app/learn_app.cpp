#include "learn_app.hpp"

#include "pronk/common/archive_yaml.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "pronk/common/data_dir.hpp"
#include "pronk/common/progress.hpp"
#include "pronk/learner/filc.hpp"
#include "pronk/learner/learning.hpp"
#include "pronk/learner/metered_plant.hpp"
#include "pronk/learner/run_output.hpp"
#include "pronk/learner/sim_plant.hpp"

namespace pronk::learner {
namespace {

using namespace pronk::learner;
using Clock = std::chrono::steady_clock;

LiftedModel obtainModel(const LearnArgs& a, const FilcProblem& problem,
                        const sim::SimConfig& flat_cfg, int workers,
                        EpisodicPlant* use_plant = nullptr) {
  if (!a.h_in.empty()) {
    LiftedModel m = loadLiftedModel(a.h_in);
    m.checkCompatible(problem);
    std::printf("H loaded from %s (%s)\n", a.h_in.c_str(), m.source.c_str());
    return m;
  }
  std::unique_ptr<EpisodicPlant> own;
  if (use_plant == nullptr) {
    own = makeSimEpisodicPlant(flat_cfg, workers);
    use_plant = own.get();
  }
  LiftedModel m = identifyLiftedModel(problem, *use_plant);
  std::printf("H identified: %d episodes (a = %.3g N m s) on %d worker(s) in %.3f s\n", m.episodes,
              m.excitation_amplitude, workers, m.identification_wall_s);
  return m;
}

void printConvergence(const ConvergenceReport& c) {
  std::printf(
      "convergence: rho(I - L W H) = %.9f = 1 - %.3g (%s), ||I - L W H||_2 = %.6f, cond(H) = "
      "%.3g\n",
      c.spectral_radius, 1.0 - c.spectral_radius,
      c.converges() ? "< 1: converges" : ">= 1: NOT guaranteed", c.max_singular_value,
      c.h_condition);
  if (c.unlearned_directions > 0) {
    std::printf(
        "             W has %d zero entries: %d directions stay uncorrected (eigenvalue 1); "
        "rho on the learned subspace = %.9f (%s)\n",
        c.unlearned_directions, c.unlearned_directions, c.learned_radius,
        c.convergesOnLearnedSubspace() ? "< 1" : ">= 1: NOT guaranteed");
  }
}

/// A previous cycle's final plant state (--state-in, pronk.sim_state/1), moved to x = 0.
std::vector<double> readStateIn(const std::string& path) {
  std::vector<double> state;
  nlohmann::json j;
  try {
    std::ifstream f(path);
    if (!f) throw std::runtime_error("cannot open");
    j = nlohmann::json::parse(f);
  } catch (const std::exception& e) {
    throw std::invalid_argument("--state-in " + path + ": " + e.what());
  }
  if (!j.is_object() || j.value("format", "") != "pronk.sim_state/1" || !j.contains("full_state") ||
      !j["full_state"].is_array())
    throw std::invalid_argument("--state-in " + path +
                                ": expected format pronk.sim_state/1 with full_state");
  for (const auto& v : j["full_state"]) {
    if (!v.is_number())
      throw std::invalid_argument("--state-in: full_state entries must be numbers");
    state.push_back(v.get<double>());
  }
  if (state.size() < 5) throw std::invalid_argument("--state-in: full_state too short");
  state[4] = 0.0;  // trunk origin x
  return state;
}

}  // namespace

LearnApp::LearnApp(LearnArgs args) : a_(std::move(args)) {
  if (a_.iterations < 0) a_.iterations = a_.continuous ? 110 : 150;
  if (a_.workers <= 0)
    a_.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  plan_ = readPlanFile(a_.plan);
  if (a_.config.empty()) {
    // Default tuning: continuous, episodic, or episodic for a rigid-leg (k = 0, "stiff") plan,
    // whose plant is the sim without parallel springs (config/episodic_stiff.yaml).
    bool rigid = true;
    for (double k : plan_.params.k_Nm_per_rad) rigid = rigid && k == 0.0;
    a_.config = pronk::dataPath(a_.continuous ? "learner/config/continuous.yaml"
                                : rigid       ? "learner/config/episodic_stiff.yaml"
                                              : "learner/config/episodic.yaml");
  }
  std::printf("learner config: %s\n", a_.config.c_str());
  std::vector<std::string> learner_sets, sim_sets;
  cfg::splitSets(a_.sets, "sim.", learner_sets, sim_sets);
  cfg_ = loadFilcConfig(a_.config, learner_sets);
  if (a_.sim_config.empty()) {
    // The learner config may name the plant configuration its tuning belongs to.
    const std::string rel = cfg_.sim_config.empty() ? "sim/config/default.yaml" : cfg_.sim_config;
    a_.sim_config = rel.front() == '/' ? rel : pronk::dataPath(rel);
  }
  std::printf("plant: %s (outputs at the %s)\n", a_.sim_config.c_str(),
              cfg_.output_point == "com" ? "whole-body CoM" : "trunk origin");
  sim_cfg_ = sim::loadSimConfig(a_.sim_config, sim_sets);
  // The learner config decides which point the plant's sagittal state describes.
  sim_cfg_.outputs.point = cfg_.output_point == "com" ? sim::OutputConfig::Point::kCenterOfMass
                                                      : sim::OutputConfig::Point::kTrunkOrigin;
  std::filesystem::create_directories(a_.out);
  FilcProblem check(plan_, cfg_);  // validates the instances against the plan
  // The configs as used, beside the outputs (docs/learner.md "Outputs").
  cfg::writeResolved(a_.out + "/config.resolved.yaml", FilcFile{cfg_},
                     cfg::provenance(a_.config, learner_sets));
  cfg::writeResolved(a_.out + "/sim_config.resolved.yaml", sim_cfg_,
                     cfg::provenance(a_.sim_config, sim_sets) +
                         "\noutputs.point: the learner config's output_point");
}

int LearnApp::run() { return a_.continuous ? continuous() : episodic(); }

void LearnApp::plots(const std::string& mode) const {
  if (!a_.plots) return;
  const std::string cmd = "/usr/bin/python3 " +
                          pronk::dataPath("learner/scripts/plot_learning.py") + " --mode " + mode +
                          " '" + a_.out + "'";
  if (std::system(cmd.c_str()) != 0) std::cerr << "warning: plotting failed (" << cmd << ")\n";
}

int LearnApp::episodic() {
  const LearnArgs& a = a_;
  const Plan& plan = plan_;
  FilcConfig cfg = cfg_;
  const auto t0 = Clock::now();
  const double cpu0 = processCpuSeconds();
  if (a.replace_nominal) cfg.add_nominal = false;
  const FilcProblem problem(plan, cfg);
  // One plant for identification and learning (single episodes run on its first simulator),
  // metered per phase (summary.json "phases").
  auto plant_ptr = makeSimEpisodicPlant(sim_cfg_, a.workers);
  MeteredEpisodicPlant plant(*plant_ptr, "H identification");
  const LiftedModel model = obtainModel(a, problem, sim_cfg_, a.workers, &plant);
  saveLiftedModel(model, a.out + "/H.json");
  const double t_ident = std::chrono::duration<double>(Clock::now() - t0).count();
  EpisodicOptions opt;
  opt.iterations = a.iterations;
  opt.reidentify_every = a.reidentify;
  opt.record_final_trajectory = true;
  for (int j : {0, 1, 2, 5, 10, 20, 50, 100})
    if (j < a.iterations - 1) opt.record_iterations.push_back(j);
  if (!a.weights_in.empty()) {
    const WeightsFile w = loadWeights(a.weights_in);
    if (w.alpha.size() != problem.numColumns())
      throw std::invalid_argument("--weights-in: wrong number of weights");
    opt.initial_weights = w.alpha;
  }
  LearningCsv csv(a.out + "/learning.csv", /*energy_audit=*/true);
  const pronk::Progress progress(a.iterations);
  opt.on_phase = [&](const std::string& name) { plant.setPhase(name); };
  opt.on_iteration = [&](const IterationRecord& r) {
    csv.write(r);
    if (!a.quiet) {
      if (r.plant_ok) {
        std::printf("iter %4d  mae %.4e  cot %7.3f  wall %7.3f s  %s\n", r.iteration, r.mae, r.cot,
                    r.wall_s, progress.tag(r.iteration + 1).c_str());
      } else {
        std::printf("iter %4d  plant failed: %s  wall %7.3f s  %s\n", r.iteration,
                    r.plant_status.c_str(), r.wall_s, progress.tag(r.iteration + 1).c_str());
      }
      std::fflush(stdout);
    }
  };
  {
    const Eigen::MatrixXd L = learningGain(problem, model);
    printConvergence(convergenceReport(L, model.H, problem.wDiagonal()));
  }
  const EpisodicOutcome out = runEpisodic(problem, model, plant, opt, t_ident);
  csv.close();
  const double total_wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double total_cpu = processCpuSeconds() - cpu0;
  const std::vector<PhaseStats> phases = plant.phases();

  // Open-loop baseline (not timed): plan torques only.
  const PlantResult ol = runOpenLoop(problem, *plant_ptr, true);
  double ol_mae = std::nan("");
  if (ol.outputs.size() == problem.outputTimes().size()) {
    ol_mae = meanAbsoluteError(problem.reference() - problem.stack(ol.outputs));
  }

  writeWeightsJson(a.out + "/weights.json", problem, out.final_weights, "episodic",
                   "pronk-learn episodic, plan case '" + plan.case_name + "'");
  writeTrajectoryCsv(a.out + "/tracking.csv", out.final_run);
  writeTrajectoryCsv(a.out + "/openloop.csv", ol);
  writeReferenceCsv(a.out + "/reference.csv", problem);
  writeProfileCsv(a.out + "/input.csv", problem.profile(out.final_weights), problem.duration());
  for (const auto& [j, r] : out.recorded)
    writeTrajectoryCsv(a.out + "/tracking_iter" + std::to_string(j) + ".csv", r);

  const IterationRecord& last = out.history.back();
  // MAE of the reported run (the last iteration, or the best weights after a stop).
  double final_mae = last.mae;
  if (out.status != LearnStatus::kCompleted) {
    final_mae = out.final_run.outputs.size() == problem.outputTimes().size()
                    ? meanAbsoluteError(problem.reference() - problem.stack(out.final_run.outputs))
                    : std::nan("");
  }
  EpisodicSummary sum;
  sum.plan_case = plan.case_name;
  sum.status = toString(out.status);
  sum.last_iteration_mae = last.mae;
  sum.open_loop_mae = ol_mae;
  sum.open_loop_cot = ol.cot;
  sum.open_loop_energy_audit = ol.energy_audit;
  sum.add_nominal = cfg.add_nominal;
  sum.convergence = out.convergence;
  sum.h_identification_wall_s = t_ident;
  sum.total_wall_s = total_wall;
  sum.total_cpu_s = total_cpu;
  sum.phases = phases;
  nlohmann::json s = episodicSummaryJson(out, sum);
  s["planned_cot"] = plan.cot;
  s["final_mae"] = final_mae;
  s["final_cot"] = out.final_run.cot;
  s["open_loop_status"] = ol.status;
  s["max_singular_value"] = out.convergence.max_singular_value;
  s["workers"] = a.workers;
  s["clamped_total"] = out.clamp_count;
  s["reidentify_every"] = a.reidentify > 0 ? a.reidentify : cfg.reidentify_every;
  s["model_update"] = cfg.model_update == FilcConfig::ModelUpdate::kBroyden ? "broyden" : "fixed";
  s["step_control"] =
      cfg.step_control == FilcConfig::StepControl::kBacktrack ? "backtrack" : "none";
  s["output_point"] = cfg.output_point;
  s["reidentifications"] = out.reidentifications;
  s["excitation_amplitude_Nms"] = model.excitation_amplitude;
  s["variance_s2"] = cfg.variance_s2;
  s["q"] = cfg.q;
  s["s"] = cfg.s;
  writeJsonFile(a.out + "/summary.json", s);

  std::printf("open loop (plan torques, no learning): mae %.4f  cot %.3f  (%s)\n", ol_mae, ol.cot,
              ol.status.c_str());
  std::printf("fILC after %zu iterations: mae %.4e  cot %.3f  (planned cot %.3f)  status %s%s\n",
              out.history.size(), final_mae, out.final_run.cot, plan.cot,
              toString(out.status).c_str(),
              out.status == LearnStatus::kCompleted ? "" : " (reported: best weights)");
  std::printf("total wall time (H identification + %zu iterations): %.3f s, CPU %.3f s\n",
              out.history.size(), total_wall, total_cpu);
  std::printf("%s", formatPhaseTable(phases, total_wall, total_cpu).c_str());
  if (out.reused_episodes > 0)
    std::printf("(%d iterations used the d episode of an identification at the same weights)\n",
                out.reused_episodes);
  plots("episodic");
  return out.status == LearnStatus::kCompleted ? 0 : 1;
}

int LearnApp::continuous() {
  const LearnArgs& a = a_;
  const Plan& plan = plan_;
  FilcConfig cfg = cfg_;
  const sim::SimConfig& flat_cfg = sim_cfg_;
  const auto t0 = Clock::now();
  if (a.replace_nominal) cfg.add_nominal = false;
  const std::vector<double> state_in =
      a.state_in.empty() ? std::vector<double>{} : readStateIn(a.state_in);
  const FilcProblem problem(plan, cfg);
  const LiftedModel model = obtainModel(a, problem, flat_cfg, a.workers);
  saveLiftedModel(model, a.out + "/H.json");

  sim::SimConfig cfg_t = flat_cfg;
  if (a.terrain == "rough") {
    cfg_t.terrain.type = sim::TerrainConfig::Type::kRough;
    cfg_t.terrain.seed = a.seed;
    cfg_t.terrain.amplitude_m = a.amplitude;
  } else {
    cfg_t.terrain.type = sim::TerrainConfig::Type::kFlat;
  }
  SimContinuousPlant plant(cfg_t);
  ContinuousOptions opt;
  opt.iterations = a.iterations;
  opt.from_standstill = !a.from_apex;
  opt.actuator_limit_Nm = sagittalTorqueLimits(flat_cfg.joints.torque_limit_Nm);
  if (!state_in.empty()) opt.initial_full_state = state_in;
  if (!a.weights_in.empty()) {
    const WeightsFile w = loadWeights(a.weights_in);
    if (w.alpha.size() != problem.numColumns())
      throw std::invalid_argument("--weights-in: wrong number of weights");
    if (std::abs(w.variance_s2 - cfg.variance_s2) > 1e-12) {
      std::printf("warning: weights were learned with sigma^2 = %g, config uses %g\n",
                  w.variance_s2, cfg.variance_s2);
    }
    opt.initial_weights = w.alpha;
  }
  StridesCsv csv(a.out + "/strides.csv", {/*feedforward_and_audit=*/true, {}});
  const pronk::Progress progress(a.iterations);
  opt.on_iteration = [&](const IterationRecord& r) {
    csv.write(r);
    if (!a.quiet) {
      if (!r.plant_ok) {
        std::printf("stride %4d  %s  dist %7.3f m  wall %7.2f s  %s\n", r.iteration,
                    r.plant_status.c_str(), r.distance_m, r.wall_s,
                    progress.tag(r.iteration + 1).c_str());
        std::fflush(stdout);
        return;
      }
      std::printf("stride %4d  mae %.4e  wmae %.4e  dist %7.3f m  T %.3f s  wall %7.2f s  %s\n",
                  r.iteration, r.mae, r.weighted_mae, r.distance_m, r.stride_time_s, r.wall_s,
                  progress.tag(r.iteration + 1).c_str());
      std::fflush(stdout);
    }
  };
  {
    const Eigen::MatrixXd L = learningGain(problem, model);
    printConvergence(convergenceReport(L, model.H, problem.wDiagonal()));
  }
  const ContinuousOutcome out = runContinuous(problem, model, plant, opt);
  csv.close();
  writeComPathCsv(a.out + "/com_path.csv", out.t_s, out.x,
                  [&](double x_m) { return plant.simulator().terrainHeight(x_m, 0.0); });
  writeReferenceCsv(a.out + "/reference.csv", problem);
  writeWeightsJson(
      a.out + "/weights.json", problem, out.final_weights, "continuous",
      "pronk-learn continuous, terrain " + a.terrain + ", plan case '" + plan.case_name + "'");
  // The feedforward the plant receives for the final weights (saturated with feedforward_limit:
  // clip).
  writeProfileCsv(
      a.out + "/input.csv",
      cfg.feedforward_limit == FilcConfig::FeedforwardLimit::kClip
          ? FeedforwardLimiter(problem, *opt.actuator_limit_Nm).clipped(out.final_weights)
          : problem.profile(out.final_weights),
      problem.duration());
  if (!out.final_full_state.empty()) {
    nlohmann::json st;
    st["format"] = "pronk.sim_state/1";
    st["layout"] = "pronk::sim::EpisodeResult::final_full_state (37 values)";
    st["full_state"] = out.final_full_state;
    st["note"] =
        "end of the continuous cycle (an apex unless it fell); --state-in continues from it";
    writeJsonFile(a.out + "/final_state.json", st);
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  ContinuousSummary sum;
  sum.plan_case = plan.case_name;
  sum.status = toString(out.status);
  sum.weights_in = a.weights_in;
  sum.falls = out.falls;
  sum.wall_s = wall;
  nlohmann::json s = continuousSummaryJson(out, sum);
  s["terrain"] = a.terrain;
  s["seed"] = a.seed;
  s["amplitude_m"] = a.terrain == "rough" ? a.amplitude : 0.0;
  s["actuator_limit_Nm"] = *opt.actuator_limit_Nm;
  s["feedforward_limit"] = cfg.feedforward_limit == FilcConfig::FeedforwardLimit::kProject
                               ? "project"
                           : cfg.feedforward_limit == FilcConfig::FeedforwardLimit::kClip ? "clip"
                                                                                          : "none";
  {
    SagittalLimits pk{};
    for (const auto& r : out.history)
      for (int i = 0; i < kNumSagittalInputs; ++i) pk[i] = std::max(pk[i], r.ff_peak_Nm[i]);
    s["feedforward_peak_Nm"] = pk;
  }
  s["sim_time_s"] = out.t_s.empty() ? 0.0 : out.t_s.back();
  s["state_in"] = a.state_in;
  writeJsonFile(a.out + "/summary.json", s);
  const IterationRecord* last_ok = lastPlantOk(out.history);
  std::printf(
      "continuous (%s): %zu strides, distance %.3f m, falls %d, final mae %.4e, status %s, wall "
      "%.1f s\n",
      a.terrain.c_str(), out.history.size(), out.distance_m, out.falls,
      last_ok ? last_ok->mae : std::nan(""), toString(out.status).c_str(), wall);
  plots("continuous");
  return (out.falls == 0 && out.status == LearnStatus::kCompleted) ? 0 : 1;
}

}  // namespace pronk::learner
