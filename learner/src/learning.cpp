#include "pronk/learner/learning.hpp"

#include "pronk/learner/input_cost.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace pronk::learner {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

PlantResult runOpenLoop(const FilcProblem& problem, EpisodicPlant& plant, bool record_trajectory) {
  EpisodeSpec spec = problem.episodeSpec(problem.openLoopProfile(), record_trajectory);
  spec.stop_on_fall = false;
  return plant.run(spec);
}

EpisodicOutcome runEpisodic(const FilcProblem& problem, const LiftedModel& model,
                            EpisodicPlant& plant, const EpisodicOptions& options,
                            double wall_offset_s) {
  if (options.iterations < 1) throw std::invalid_argument("iterations: must be >= 1");
  const auto t0 = Clock::now();
  EpisodicOutcome out;
  // L and the input-cost K (input_weight 0: the thesis gain, K = 0).
  const LqGains gains = learningGains(problem, model);
  out.convergence = convergenceReport(gains.L, model.H, problem.wDiagonal(), gains.K);
  const FilcConfig& cfg = problem.config();
  FilcUpdater upd(gains.L, problem.reference(), problem.wDiagonal(), cfg.weight_bound,
                  cfg.divergence_iterations);
  upd.setInputCost(gains.K);
  const auto setGains = [&](const LiftedModel& m) {
    const LqGains g = learningGains(problem, m);
    upd.setGain(g.L);
    upd.setInputCost(g.K);
  };
  if (cfg.step_control == FilcConfig::StepControl::kBacktrack)
    upd.enableStepControl(cfg.step_shrink);
  if (options.initial_weights) upd.setWeights(*options.initial_weights);
  const int reident =
      options.reidentify_every > 0 ? options.reidentify_every : cfg.reidentify_every;
  const bool broyden = cfg.model_update == FilcConfig::ModelUpdate::kBroyden;
  LiftedModel current = model;  // H as updated by Broyden / re-identification
  Eigen::VectorXd prev_alpha, prev_Y;
  auto phase = [&](const char* name) {
    if (options.on_phase) options.on_phase(name);
  };
  phase("iterations");

  for (int j = 0; j < options.iterations; ++j) {
    const bool last = j + 1 == options.iterations;
    const bool stepctl = cfg.step_control == FilcConfig::StepControl::kBacktrack;
    const bool periodic = reident > 0 && j > 0 && j % reident == 0;
    const bool on_reject = stepctl && cfg.reidentify_after_rejections > 0 && j > 0 &&
                           upd.growCount() > 0 &&
                           upd.growCount() % cfg.reidentify_after_rejections == 0;
    if (periodic || on_reject) {
      // With step control the model is refreshed where learning continues: the best weights.
      phase("H re-identification");
      try {
        current = identifyLiftedModel(problem, plant, stepctl ? upd.bestWeights() : upd.weights());
      } catch (const std::runtime_error& e) {
        // An excitation episode failed (e.g. the robot fell at the current weights): stop like
        // a failed iteration, keeping the best weights, instead of losing the whole run.
        upd.failPlant();
        IterationRecord rec;
        rec.iteration = j;
        rec.plant_ok = false;
        rec.plant_status = e.what();
        rec.wall_s = wall_offset_s + since(t0);
        out.history.push_back(rec);
        if (options.on_iteration) options.on_iteration(rec);
        break;
      }
      phase("iterations");
      setGains(current);
      if (stepctl) upd.replanFromBest(1.0);
      ++out.reidentifications;
      prev_alpha.resize(0);
    }
    const Eigen::VectorXd alpha = upd.weights();
    const bool keep = std::find(options.record_iterations.begin(), options.record_iterations.end(),
                                j) != options.record_iterations.end();
    const bool record = keep || (last && options.record_final_trajectory);
    PlantResult r;
    if (!record && options.reuse_identification_episode && current.d_run &&
        current.d_weights.size() == alpha.size() && current.d_weights == alpha) {
      // The identification already ran this very episode (same spec, deterministic plant).
      r = *current.d_run;
      ++out.reused_episodes;
    } else {
      r = plant.run(problem.episodeSpec(problem.profile(alpha), record));
    }
    current.d_run.reset();
    if (keep) out.recorded.emplace_back(j, r);
    IterationRecord rec;
    rec.iteration = j;
    rec.plant_ok = r.ok;
    rec.plant_status = r.status;
    rec.cot = r.cot;
    rec.energy_J = r.energy_J;
    rec.energy_audit = r.energy_audit;
    rec.distance_m = r.distance_m;
    rec.stride_time_s = r.duration_s;
    rec.end_state = r.final_state;
    if (!r.ok) {
      upd.failPlant();
      rec.wall_s = wall_offset_s + since(t0);
      out.history.push_back(rec);
      if (options.on_iteration) options.on_iteration(rec);
      break;
    }
    const Eigen::VectorXd Y = problem.stack(r.outputs);
    if (broyden && !last && prev_alpha.size() == alpha.size()) {
      // Secant information of this trial relative to the previous one (no extra episode).
      current.H = broydenUpdate(current.H, alpha - prev_alpha, Y - prev_Y);
      setGains(current);
    }
    prev_alpha = alpha;
    prev_Y = Y;
    const FilcUpdater::Step st = upd.observe(Y);
    rec.mae = st.mae;
    rec.weighted_mae = st.metric;
    rec.clamped = st.clamped;
    rec.wall_s = wall_offset_s + since(t0);
    out.history.push_back(rec);
    if (options.on_iteration) options.on_iteration(rec);
    if (last) {
      out.final_weights = alpha;
      out.final_run = std::move(r);
    }
    if (st.status != LearnStatus::kRunning) break;
  }
  out.status = upd.status() == LearnStatus::kRunning ? LearnStatus::kCompleted : upd.status();
  out.best_weights = upd.bestWeights();
  out.best_mae = upd.bestMae();
  out.clamp_count = upd.clampCount();
  if (out.status != LearnStatus::kCompleted) {
    // Stopped early: report a run with the best weights.
    out.final_weights = upd.bestWeights();
    phase("final run");
    out.final_run = plant.run(
        problem.episodeSpec(problem.profile(out.final_weights), options.record_final_trajectory));
  }
  out.wall_s = wall_offset_s + since(t0);
  return out;
}

ContinuousOutcome runContinuous(const FilcProblem& problem, const LiftedModel& model,
                                ContinuousPlant& plant, const ContinuousOptions& options) {
  if (options.iterations < 1) throw std::invalid_argument("iterations: must be >= 1");
  const auto t0 = Clock::now();
  if (problem.config().input_weight != 0.0)
    throw std::invalid_argument("input_weight: the input cost is episodic only (set it to 0)");
  ContinuousOutcome out;
  const Eigen::MatrixXd L = learningGain(problem, model);
  out.convergence = convergenceReport(L, model.H, problem.wDiagonal());
  // Reference x is taken relative to the plan's start, outputs relative to the stride start.
  Eigen::VectorXd ybar = problem.reference();
  const double x_ref0 = problem.initialState()[0];
  for (int k = 0; k < problem.numInstances(); ++k) ybar(kNumOutputs * k) -= x_ref0;
  FilcUpdater upd(L, ybar, problem.wDiagonal(), problem.config().weight_bound,
                  problem.config().divergence_iterations);
  std::optional<FeedforwardLimiter> limiter;
  if (options.actuator_limit_Nm) limiter.emplace(problem, *options.actuator_limit_Nm);
  using FL = FilcConfig::FeedforwardLimit;
  const FL mode = problem.config().feedforward_limit;
  if (mode != FL::kNone && !limiter)
    throw std::invalid_argument("feedforward_limit: needs the plant's actuator limits");
  const bool project = mode == FL::kProject;
  const bool clip = mode == FL::kClip;
  const double leak = problem.config().weight_leak;
  if (options.initial_weights) {
    Eigen::VectorXd a = *options.initial_weights;
    if (project) limiter->project(a);
    upd.setWeights(a);
  }

  if (options.initial_full_state) {
    if (!plant.resetToFullState(*options.initial_full_state))
      throw std::invalid_argument("initial_full_state: the plant cannot start from this state");
  } else if (options.from_standstill) {
    plant.resetStanding();
  } else {
    plant.resetTo(problem.initialState());
  }
  const int last_node = problem.nodes().back();
  const int total_nodes = static_cast<int>(problem.referenceTimes().size()) - 1;
  double x_start = 0.0;
  bool have_start = false;
  for (int j = 0; j < options.iterations; ++j) {
    StrideSpec spec;
    spec.profile = clip ? limiter->clipped(upd.weights()) : problem.profile(upd.weights());
    spec.output_times_s = problem.outputTimes();
    spec.min_end_s = problem.config().double_stride
                         ? problem.plan().takeoffTime() + problem.plan().strideTime()
                         : problem.plan().takeoffTime();
    spec.max_end_s = options.max_stride_factor * problem.duration();
    spec.end_at_apex = true;
    spec.record_trajectory = options.record_trajectory;
    spec.sync_touchdown = problem.config().sync_touchdown;
    spec.planned_touchdown_s = problem.plan().touchdownTime();
    spec.flight_q_rad = problem.flightPosture();
    spec.flight_until_touchdown = problem.flightPostureUntilTouchdown();
    StrideResult r = plant.runStride(spec);
    IterationRecord rec;
    if (limiter) {
      rec.ff_peak_Nm = limiter->peak(upd.weights());
      if (clip)  // what the plant received
        for (int i = 0; i < kNumSagittalInputs; ++i)
          rec.ff_peak_Nm[i] = std::min(rec.ff_peak_Nm[i], limiter->limits()[i]);
    }
    if (!have_start) {
      x_start = r.start_state[0];
      have_start = true;
    }
    if (options.record_trajectory) {
      out.t_s.insert(out.t_s.end(), r.t_s.begin(), r.t_s.end());
      out.x.insert(out.x.end(), r.x.begin(), r.x.end());
    }
    rec.iteration = j;
    rec.plant_ok = r.ok;
    rec.plant_status = r.status;
    rec.cot = r.cot;
    rec.energy_J = r.energy_J;
    rec.energy_audit = r.energy_audit;
    rec.stride_time_s = r.duration_s;
    rec.end_state = r.final_state;
    rec.distance_m = r.final_state[0] - x_start;
    out.distance_m = rec.distance_m;
    if (!r.ok) {
      ++out.falls;
      upd.failPlant();
      rec.wall_s = since(t0);
      out.history.push_back(rec);
      if (options.on_iteration) options.on_iteration(rec);
      break;
    }
    std::vector<SagittalState> outputs = r.outputs;
    for (std::size_t k = 0; k < outputs.size(); ++k) {
      if (problem.nodes()[k] == last_node && last_node == total_nodes) outputs[k] = r.final_state;
      outputs[k][0] -= r.start_state[0];
    }
    const FilcUpdater::Step st = upd.observe(problem.stack(outputs));
    if (leak > 0.0 && st.status == LearnStatus::kRunning) {
      // Leaky update: (1 - lambda) alpha_j + L W E_j (the step was clamped to the bound).
      upd.setNextWeights(upd.weights() - leak * upd.lastTrialWeights());
    }
    if (project && st.status == LearnStatus::kRunning) {
      Eigen::VectorXd next = upd.weights();
      rec.ff_projected = limiter->project(next);
      if (rec.ff_projected > 0) upd.setNextWeights(next);
    }
    rec.mae = st.mae;
    rec.weighted_mae = st.metric;
    rec.clamped = st.clamped;
    rec.error = ybar - problem.stack(outputs);
    rec.wall_s = since(t0);
    out.history.push_back(rec);
    if (options.on_iteration) options.on_iteration(rec);
    if (st.status != LearnStatus::kRunning) break;
  }
  out.status = upd.status() == LearnStatus::kRunning ? LearnStatus::kCompleted : upd.status();
  out.final_weights = upd.weights();
  out.best_weights = upd.bestWeights();
  out.clamp_count = upd.clampCount();
  out.final_full_state = plant.fullState();
  out.wall_s = since(t0);
  return out;
}

}  // namespace pronk::learner
