// pronk-learn: fILC against the pronk::sim plant (docs/learner.md).
//
//   pronk-learn --plan plan.json --iterations 150 --out DIR            (episodic)
//   pronk-learn --continuous --plan plan.json --iterations 110 --terrain flat|rough
//               [--seed N] [--amplitude M] [--weights-in FILE] --out DIR
//
// Exit codes: 0 success, 1 learning/plant failure, 2 bad input.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "pronk/common/cli_args.hpp"
#include "pronk/common/config.hpp"
#include "pronk/common/plan.hpp"
#include "pronk/ilc/config.hpp"
#include "pronk/ilc/filc.hpp"
#include "pronk/ilc/learning.hpp"
#include "pronk/ilc/metered_plant.hpp"
#include "pronk/ilc/sim_plant.hpp"

namespace {

using namespace pronk;
using namespace pronk::ilc;
using Clock = std::chrono::steady_clock;

const char* kUsage =
    "usage: pronk-learn --plan PLAN.json --out DIR [--iterations N] [options]\n"
    "  episodic (default): reset to the plan's apex every iteration (150 iterations)\n"
    "  --continuous            no reset between strides (110 iterations), from standstill\n"
    "  --terrain flat|rough    continuous terrain (default flat)\n"
    "  --seed N                rough terrain seed (default 1)\n"
    "  --amplitude M           rough terrain amplitude in m (default 0.02)\n"
    "  --from-apex             continuous: start at the plan's apex instead of standstill\n"
    "  --state-in FILE         continuous: start from a saved plant state (final_state.json of a\n"
    "                          previous cycle, x moved to 0) instead of standstill\n"
    "  --config FILE           learner YAML (default learner/config/continuous.yaml, or\n"
    "                          episodic.yaml / episodic_stiff.yaml for a plan with / without "
    "springs)\n"
    "  --sim-config FILE       sim YAML (default: the learner config's sim_config, else\n"
    "                          sim/config/default.yaml)\n"
    "  --workers N             parallel simulators for H identification (default: cores)\n"
    "  --h-in FILE             use this H instead of identifying it\n"
    "  --weights-in FILE       initial weights (e.g. from a previous cycle)\n"
    "  --replace-nominal       learned feedforward replaces the plan torques\n"
    "  --reidentify N          episodic extension: re-identify H at the current weights every N "
    "iterations\n"
    "  --no-plots              skip the matplotlib PNGs\n"
    "  --quiet                 no per-iteration lines\n";

struct Args {
  std::string plan, out, config, sim_config, h_in, weights_in, state_in, terrain = "flat";
  int iterations = -1;
  int workers = 0;
  int reidentify = 0;
  unsigned seed = 1;
  double amplitude = 0.02;
  bool continuous = false, replace_nominal = false, plots = true, quiet = false, from_apex = false;
};

Args parseArgs(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(f + ": missing value");
      return argv[++i];
    };
    if (f == "--plan")
      a.plan = value();
    else if (f == "--out")
      a.out = value();
    else if (f == "--iterations")
      a.iterations = static_cast<int>(parseIntArg(f, value(), 1, 100000));
    else if (f == "--config")
      a.config = value();
    else if (f == "--sim-config")
      a.sim_config = value();
    else if (f == "--workers")
      a.workers = static_cast<int>(parseIntArg(f, value(), 1, 256));
    else if (f == "--h-in")
      a.h_in = value();
    else if (f == "--reidentify")
      a.reidentify = static_cast<int>(parseIntArg(f, value(), 0, 100000));
    else if (f == "--weights-in")
      a.weights_in = value();
    else if (f == "--terrain") {
      a.terrain = value();
      if (a.terrain != "flat" && a.terrain != "rough")
        throw UsageError("--terrain: expected flat or rough");
    } else if (f == "--seed")
      a.seed = static_cast<unsigned>(parseIntArg(f, value(), 0, 4294967295L));
    else if (f == "--amplitude")
      a.amplitude = parseDoubleArg(f, value(), 0.0, 0.2);
    else if (f == "--continuous")
      a.continuous = true;
    else if (f == "--from-apex")
      a.from_apex = true;
    else if (f == "--state-in")
      a.state_in = value();
    else if (f == "--replace-nominal")
      a.replace_nominal = true;
    else if (f == "--no-plots")
      a.plots = false;
    else if (f == "--quiet")
      a.quiet = true;
    else if (f == "--help" || f == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else {
      throw UsageError("unknown argument '" + f + "'");
    }
  }
  if (a.plan.empty()) throw UsageError("--plan is required");
  if (a.out.empty()) throw UsageError("--out is required");
  if (!a.continuous && a.terrain != "flat") throw UsageError("--terrain needs --continuous");
  if (!a.continuous && !a.state_in.empty()) throw UsageError("--state-in needs --continuous");
  if (a.iterations < 0) a.iterations = a.continuous ? 110 : 150;
  if (a.workers <= 0)
    a.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return a;
}

std::string stateHeader() { return "x_m,z_m,pitch_rad,xd_mps,zd_mps,pitch_rate_radps"; }

void writeTrajectory(const std::string& path, const PlantResult& r) {
  std::ofstream f(path);
  f << "t_s," << stateHeader()
    << ",tau_hind_thigh_Nm,tau_hind_calf_Nm,tau_front_thigh_Nm,tau_front_calf_Nm\n";
  f.precision(10);
  for (std::size_t i = 0; i < r.t_s.size(); ++i) {
    f << r.t_s[i];
    for (double v : r.x[i]) f << ',' << v;
    for (double v : r.u_Nm[i]) f << ',' << v;
    f << '\n';
  }
}

void writeReference(const std::string& path, const FilcProblem& p) {
  std::ofstream f(path);
  f << "node,t_s," << stateHeader() << ",instance\n";
  f.precision(10);
  const auto& t = p.referenceTimes();
  const auto& x = p.referenceStates();
  for (std::size_t k = 0; k < t.size(); ++k) {
    const bool inst =
        std::find(p.nodes().begin(), p.nodes().end(), static_cast<int>(k)) != p.nodes().end();
    f << k << ',' << t[k];
    for (double v : x[k]) f << ',' << v;
    f << ',' << (inst ? 1 : 0) << '\n';
  }
}

void writeWeights(const std::string& path, const FilcProblem& p, const Eigen::VectorXd& alpha,
                  const std::string& mode, const std::string& note) {
  saveWeights(weightsFileFor(p, alpha, mode, note), path);
}

/// Learned input for plots: the profile sampled at 2 ms.
void writeProfile(const std::string& path, const FeedforwardProfile& prof, double duration) {
  std::ofstream f(path);
  f << "t_s,tau_hind_thigh_Nm,tau_hind_calf_Nm,tau_front_thigh_Nm,tau_front_calf_Nm\n";
  f.precision(10);
  for (double t = 0.0; t <= duration + 1e-12; t += 0.002) {
    const auto u = prof.evaluate(t);
    f << t << ',' << u[0] << ',' << u[1] << ',' << u[2] << ',' << u[3] << '\n';
  }
}

void runPlots(const Args& a, const std::string& mode) {
  if (!a.plots) return;
  const std::string cmd = "/usr/bin/python3 " + std::string(PRONK_LEARNER_SOURCE_DIR) +
                          "/scripts/plot_learning.py --mode " + mode + " '" + a.out + "'";
  if (std::system(cmd.c_str()) != 0) std::cerr << "warning: plotting failed (" << cmd << ")\n";
}

LiftedModel obtainModel(const Args& a, const FilcProblem& problem, const sim::SimConfig& flat_cfg,
                        int workers, EpisodicPlant* use_plant = nullptr) {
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

int runEpisodicCli(const Args& a, const Plan& plan, FilcConfig cfg, const sim::SimConfig& sim_cfg) {
  const auto t0 = Clock::now();
  const double cpu0 = processCpuSeconds();
  if (a.replace_nominal) cfg.add_nominal = false;
  const FilcProblem problem(plan, cfg);
  // One plant for identification and learning (single episodes run on its first simulator),
  // metered per phase (summary.json "phases").
  auto plant_ptr = makeSimEpisodicPlant(sim_cfg, a.workers);
  MeteredEpisodicPlant plant(*plant_ptr, "H identification");
  const LiftedModel model = obtainModel(a, problem, sim_cfg, a.workers, &plant);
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
  std::ofstream csv(a.out + "/learning.csv");
  csv << "iteration,mae,cot,wall_s,weighted_mae,clamped,plant_status\n";
  csv.precision(10);
  opt.on_phase = [&](const std::string& name) { plant.setPhase(name); };
  opt.on_iteration = [&](const IterationRecord& r) {
    csv << r.iteration << ',' << r.mae << ',' << r.cot << ',' << r.wall_s << ',' << r.weighted_mae
        << ',' << r.clamped << ',' << r.plant_status << '\n';
    if (!a.quiet) {
      if (r.plant_ok) {
        std::printf("iter %4d  mae %.4e  cot %7.3f  wall %7.3f s\n", r.iteration, r.mae, r.cot,
                    r.wall_s);
      } else {
        std::printf("iter %4d  plant failed: %s  wall %7.3f s\n", r.iteration,
                    r.plant_status.c_str(), r.wall_s);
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

  writeWeights(a.out + "/weights.json", problem, out.final_weights, "episodic",
               "pronk-learn episodic, plan case '" + plan.case_name + "'");
  writeTrajectory(a.out + "/tracking.csv", out.final_run);
  writeTrajectory(a.out + "/openloop.csv", ol);
  writeReference(a.out + "/reference.csv", problem);
  writeProfile(a.out + "/input.csv", problem.profile(out.final_weights), problem.duration());
  for (const auto& [j, r] : out.recorded)
    writeTrajectory(a.out + "/tracking_iter" + std::to_string(j) + ".csv", r);

  const IterationRecord& last = out.history.back();
  // MAE of the reported run (the last iteration, or the best weights after a stop).
  double final_mae = last.mae;
  if (out.status != LearnStatus::kCompleted) {
    final_mae = out.final_run.outputs.size() == problem.outputTimes().size()
                    ? meanAbsoluteError(problem.reference() - problem.stack(out.final_run.outputs))
                    : std::nan("");
  }
  nlohmann::json s;
  s["mode"] = "episodic";
  s["plan_case"] = plan.case_name;
  s["planned_cot"] = plan.cot;
  s["iterations_run"] = out.history.size();
  s["status"] = toString(out.status);
  s["final_mae"] = final_mae;
  s["last_iteration_mae"] = last.mae;
  s["final_cot"] = out.final_run.cot;
  s["best_mae"] = out.best_mae;
  s["open_loop_mae"] = ol_mae;
  s["open_loop_cot"] = ol.cot;
  s["open_loop_status"] = ol.status;
  s["spectral_radius"] = out.convergence.spectral_radius;
  s["max_singular_value"] = out.convergence.max_singular_value;
  s["h_condition"] = out.convergence.h_condition;
  s["h_identification_wall_s"] = t_ident;
  s["total_wall_s"] = total_wall;
  s["total_cpu_s"] = total_cpu;
  s["workers"] = a.workers;
  {
    nlohmann::json ph = nlohmann::json::array();
    for (const PhaseStats& p : phases)
      ph.push_back({{"phase", p.name},
                    {"calls", p.calls},
                    {"episodes", p.episodes},
                    {"wall_s", p.wall_s},
                    {"cpu_s", p.cpu_s},
                    {"episodes_per_s", p.episodesPerSecond()}});
    s["phases"] = ph;
    s["reused_episodes"] = out.reused_episodes;
  }
  s["clamped_total"] = out.clamp_count;
  s["reidentify_every"] = a.reidentify > 0 ? a.reidentify : cfg.reidentify_every;
  s["model_update"] = cfg.model_update == FilcConfig::ModelUpdate::kBroyden ? "broyden" : "fixed";
  s["step_control"] =
      cfg.step_control == FilcConfig::StepControl::kBacktrack ? "backtrack" : "none";
  s["output_point"] = cfg.output_point;
  s["reidentifications"] = out.reidentifications;
  s["add_nominal"] = cfg.add_nominal;
  s["excitation_amplitude_Nms"] = model.excitation_amplitude;
  s["variance_s2"] = cfg.variance_s2;
  s["q"] = cfg.q;
  s["s"] = cfg.s;
  std::ofstream(a.out + "/summary.json") << s.dump(1) << '\n';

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
  runPlots(a, "episodic");
  return out.status == LearnStatus::kCompleted ? 0 : 1;
}

int runContinuousCli(const Args& a, const Plan& plan, FilcConfig cfg,
                     const sim::SimConfig& flat_cfg) {
  const auto t0 = Clock::now();
  if (a.replace_nominal) cfg.add_nominal = false;
  // A previous cycle's final plant state (--state-in), moved to x = 0 (level start).
  std::vector<double> state_in;
  if (!a.state_in.empty()) {
    nlohmann::json j;
    try {
      std::ifstream f(a.state_in);
      if (!f) throw std::runtime_error("cannot open");
      j = nlohmann::json::parse(f);
    } catch (const std::exception& e) {
      throw std::invalid_argument("--state-in " + a.state_in + ": " + e.what());
    }
    if (!j.is_object() || j.value("format", "") != "pronk.sim_state/1" ||
        !j.contains("full_state") || !j["full_state"].is_array())
      throw std::invalid_argument("--state-in " + a.state_in +
                                  ": expected format pronk.sim_state/1 with full_state");
    for (const auto& v : j["full_state"]) {
      if (!v.is_number())
        throw std::invalid_argument("--state-in: full_state entries must be numbers");
      state_in.push_back(v.get<double>());
    }
    if (state_in.size() < 5) throw std::invalid_argument("--state-in: full_state too short");
    state_in[4] = 0.0;  // trunk origin x
  }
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
  std::ofstream csv(a.out + "/strides.csv");
  csv << "iteration,mae,weighted_mae,distance_m,stride_time_s,cot,wall_s,z_end_m,xd_end_mps,plant_"
         "status\n";
  csv.precision(10);
  opt.on_iteration = [&](const IterationRecord& r) {
    csv << r.iteration << ',' << r.mae << ',' << r.weighted_mae << ',' << r.distance_m << ','
        << r.stride_time_s << ',' << r.cot << ',' << r.wall_s << ',' << r.end_state[1] << ','
        << r.end_state[3] << ',' << r.plant_status << '\n';
    if (!a.quiet) {
      if (!r.plant_ok) {
        std::printf("stride %4d  %s  dist %7.3f m  wall %7.2f s\n", r.iteration,
                    r.plant_status.c_str(), r.distance_m, r.wall_s);
        std::fflush(stdout);
        return;
      }
      std::printf("stride %4d  mae %.4e  wmae %.4e  dist %7.3f m  T %.3f s  wall %7.2f s %s\n",
                  r.iteration, r.mae, r.weighted_mae, r.distance_m, r.stride_time_s, r.wall_s,
                  r.plant_ok ? "" : r.plant_status.c_str());
      std::fflush(stdout);
    }
  };
  {
    const Eigen::MatrixXd L = learningGain(problem, model);
    printConvergence(convergenceReport(L, model.H, problem.wDiagonal()));
  }
  const ContinuousOutcome out = runContinuous(problem, model, plant, opt);
  csv.close();
  {
    std::ofstream f(a.out + "/com_path.csv");
    f << "t_s," << stateHeader() << ",terrain_z_m\n";
    f.precision(10);
    for (std::size_t i = 0; i < out.t_s.size(); ++i) {
      f << out.t_s[i];
      for (double v : out.x[i]) f << ',' << v;
      f << ',' << plant.simulator().terrainHeight(out.x[i][0], 0.0) << '\n';
    }
  }
  writeReference(a.out + "/reference.csv", problem);
  writeWeights(
      a.out + "/weights.json", problem, out.final_weights, "continuous",
      "pronk-learn continuous, terrain " + a.terrain + ", plan case '" + plan.case_name + "'");
  writeProfile(a.out + "/input.csv", problem.profile(out.final_weights), problem.duration());
  if (!out.final_full_state.empty()) {
    nlohmann::json st;
    st["format"] = "pronk.sim_state/1";
    st["layout"] = "pronk::sim::EpisodeResult::final_full_state (37 values)";
    st["full_state"] = out.final_full_state;
    st["note"] =
        "end of the continuous cycle (an apex unless it fell); --state-in continues from it";
    std::ofstream(a.out + "/final_state.json") << st.dump(1) << '\n';
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  nlohmann::json s;
  s["mode"] = "continuous";
  s["terrain"] = a.terrain;
  s["seed"] = a.seed;
  s["amplitude_m"] = a.terrain == "rough" ? a.amplitude : 0.0;
  s["plan_case"] = plan.case_name;
  s["strides"] = out.history.size();
  s["distance_m"] = out.distance_m;
  s["falls"] = out.falls;
  s["status"] = toString(out.status);
  const IterationRecord* last_ok = nullptr;
  for (const auto& r : out.history)
    if (r.plant_ok) last_ok = &r;
  s["final_mae"] = last_ok ? last_ok->mae : std::nan("");
  s["final_weighted_mae"] = last_ok ? last_ok->weighted_mae : std::nan("");
  s["spectral_radius"] = out.convergence.spectral_radius;
  s["learned_subspace_radius"] = out.convergence.learned_radius;
  s["unlearned_directions"] = out.convergence.unlearned_directions;
  s["clamped_total"] = out.clamp_count;
  s["sim_time_s"] = out.t_s.empty() ? 0.0 : out.t_s.back();
  s["wall_s"] = wall;
  s["weights_in"] = a.weights_in;
  s["state_in"] = a.state_in;
  std::ofstream(a.out + "/summary.json") << s.dump(1) << '\n';
  std::printf(
      "continuous (%s): %zu strides, distance %.3f m, falls %d, final mae %.4e, status %s, wall "
      "%.1f s\n",
      a.terrain.c_str(), out.history.size(), out.distance_m, out.falls,
      last_ok ? last_ok->mae : std::nan(""), toString(out.status).c_str(), wall);
  runPlots(a, "continuous");
  return (out.falls == 0 && out.status == LearnStatus::kCompleted) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  Plan plan;
  FilcConfig cfg;
  sim::SimConfig sim_cfg;
  try {
    a = parseArgs(argc, argv);
    plan = readPlanFile(a.plan);
    if (a.config.empty()) {
      // Default tuning: continuous, episodic, or episodic for a rigid-leg (k = 0, "stiff") plan,
      // whose plant is the sim without parallel springs (config/episodic_stiff.yaml).
      bool rigid = true;
      for (double k : plan.params.k_Nm_per_rad) rigid = rigid && k == 0.0;
      a.config = std::string(PRONK_LEARNER_SOURCE_DIR) + (a.continuous ? "/config/continuous.yaml"
                                                          : rigid ? "/config/episodic_stiff.yaml"
                                                                  : "/config/episodic.yaml");
    }
    std::printf("learner config: %s\n", a.config.c_str());
    cfg = loadFilcConfig(a.config);
    if (a.sim_config.empty()) {
      // The learner config may name the plant configuration its tuning belongs to.
      const std::string rel = cfg.sim_config.empty() ? "sim/config/default.yaml" : cfg.sim_config;
      a.sim_config = rel.front() == '/' ? rel : std::string(PRONK_SOURCE_DIR) + "/" + rel;
    }
    std::printf("plant: %s (outputs at the %s)\n", a.sim_config.c_str(),
                cfg.output_point == "com" ? "whole-body CoM" : "trunk origin");
    sim_cfg = sim::loadSimConfig(a.sim_config);
    // The learner config decides which point the plant's sagittal state describes.
    sim_cfg.outputs.point = cfg.output_point == "com" ? sim::OutputConfig::Point::kCenterOfMass
                                                      : sim::OutputConfig::Point::kTrunkOrigin;
    std::filesystem::create_directories(a.out);
    FilcProblem check(plan, cfg);  // validates the instances against the plan
  } catch (const UsageError& e) {
    std::cerr << "pronk-learn: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "pronk-learn: " << e.what() << "\n";
    return 2;
  }
  try {
    return a.continuous ? runContinuousCli(a, plan, cfg, sim_cfg)
                        : runEpisodicCli(a, plan, cfg, sim_cfg);
  } catch (const std::invalid_argument& e) {
    std::cerr << "pronk-learn: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "pronk-learn: " << e.what() << "\n";
    return 1;
  }
}
