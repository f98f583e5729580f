#include "learner_node.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "pronk/common/data_dir.hpp"
#include "pronk/common/progress.hpp"
#include "pronk/learner/learning.hpp"
#include "pronk/learner/metered_plant.hpp"
#include "pronk/learner/run_output.hpp"
#include "pronk/services/convert.hpp"

#include "dds_continuous_plant.hpp"

namespace pronk::learner {
namespace {

using namespace pronk::learner;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace StatusC = pronk_msgs::msg::LearningStatus_Constants;
namespace StrideC = pronk_msgs::msg::StrideResult_Constants;

}  // namespace

int LearnerNode::runContinuousMode(const Plan& plan, const FilcConfig& cfg,
                                   const FilcProblem& problem, const sim::SimConfig& sim_cfg) {
  const auto t0 = Clock::now();
  if (cfg.sync_touchdown)
    throw std::invalid_argument(
        "config: sync_touchdown is not supported by the streaming plant (use false)");
  LiftedModel model;
  try {  // bad input: exit 2 (std::invalid_argument)
    model = loadLiftedModel(a_.h_in);
    model.checkCompatible(problem);
  } catch (const std::exception& e) {
    throw std::invalid_argument("--h-in " + a_.h_in + ": " + e.what());
  }
  ContinuousOptions opt;
  opt.iterations = a_.iterations;
  opt.from_standstill = true;  // a streaming robot starts standing
  opt.record_trajectory = true;
  opt.actuator_limit_Nm = sagittalTorqueLimits(sim_cfg.joints.torque_limit_Nm);
  if (!a_.weights_in.empty()) {
    WeightsFile w;
    try {
      w = loadWeights(a_.weights_in);
    } catch (const std::exception& e) {
      throw std::invalid_argument("--weights-in " + a_.weights_in + ": " + e.what());
    }
    if (w.alpha.size() != problem.numColumns())
      throw std::invalid_argument("--weights-in: " + std::to_string(w.alpha.size()) +
                                  " weights, the config needs " +
                                  std::to_string(problem.numColumns()));
    if (std::abs(w.variance_s2 - cfg.variance_s2) > 1e-12)
      node_.logger().warn("--weights-in: learned with another sigma^2 (" +
                          std::to_string(w.variance_s2) + ")");
    opt.initial_weights = w.alpha;
  }
  std::filesystem::create_directories(a_.out);
  writePlanFile(plan, a_.out + "/reference_plan.json");
  saveLiftedModel(model, a_.out + "/H.json");
  const Eigen::MatrixXd L = learningGain(problem, model);
  const ConvergenceReport conv = convergenceReport(L, model.H, problem.wDiagonal());

  DdsContinuousOptions po;
  po.settle_s = a_.settle_s;
  po.stand_timeout_s = a_.stand_timeout_s;
  po.stream_timeout_s = a_.stream_timeout_s;
  po.command_rate_hz = a_.command_rate_hz;
  po.hold_kp = sim_cfg.kp_default;
  po.hold_kd = sim_cfg.kd_default;
  po.hold_q_ref = sim_cfg.joints.spring_rest_rad;
  po.spring_k = sim_cfg.joints.spring_k_Nm_per_rad;
  po.spring_rest = sim_cfg.joints.spring_rest_rad;
  po.gravity_mps2 = sim_cfg.gravity_mps2;
  po.fall_min_trunk_height_m = sim_cfg.fall.min_trunk_height_m;
  po.fall_max_abs_pitch_rad = sim_cfg.fall.max_abs_pitch_rad;
  po.fall_max_abs_roll_rad = sim_cfg.fall.max_abs_roll_rad;
  po.mass_kg = sim::Simulator(sim_cfg).totalMass();
  DdsContinuousPlant plant(node_, po);
  {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "continuous: H from %s; rho(I - L W H) = %.9f, learned subspace %.9f "
                  "(%d unlearned directions); waiting for a standing robot",
                  a_.h_in.c_str(), conv.spectral_radius, conv.learned_radius,
                  conv.unlearned_directions);
    status(StatusC::STATE_IDLE, 0, 0, 0, 0, {}, buf);
  }

  StridesCsv csv(a_.out + "/strides.csv",
                 {/*feedforward_and_audit=*/false,
                  {"ended_at_apex", "t_start_s", "t_touchdown_s", "t_takeoff_s", "max_gap_s"}});
  double best = std::numeric_limits<double>::infinity();
  const std::string note =
      "pronk-learner continuous (DDS streaming), plan case '" + plan.case_name + "'";
  int apex_strides = 0;
  std::mutex wmu;
  std::condition_variable wcv;
  std::optional<std::vector<double>> pending_w;
  bool wstop = false;
  std::thread writer([&] {
    std::unique_lock<std::mutex> lock(wmu);
    for (;;) {
      wcv.wait(lock, [&] { return wstop || pending_w.has_value(); });
      if (!pending_w) return;
      const std::vector<double> w = *pending_w;
      pending_w.reset();
      lock.unlock();
      if (static_cast<int>(w.size()) == problem.numColumns()) {
        try {
          writeWeightsJson(
              a_.out + "/weights.json", problem,
              Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size())),
              "continuous", note + ", running (weights of the last stride)");
        } catch (const std::exception& e) {
          node_.logger().warn(std::string("weights.json: ") + e.what());
        }
      }
      lock.lock();
      if (wstop && !pending_w) return;
    }
  });
  const pronk::Progress progress(a_.iterations);
  opt.on_iteration = [&](const IterationRecord& r) {
    const StrideInfo& si = plant.lastStride();
    if (si.ended_at_apex) ++apex_strides;
    csv.write(r, {si.ended_at_apex ? 1.0 : 0.0, si.t_start_s, si.t_touchdown_s, si.t_takeoff_s,
                  si.max_gap_s});
    if (r.plant_ok && std::isfinite(r.mae)) best = std::min(best, r.mae);
    pronk_msgs::msg::StrideResult sr;
    sr.stamp(services::now());
    sr.iteration(static_cast<std::uint32_t>(r.iteration));
    sr.profile_id(si.profile_id);
    const bool fell = r.plant_status.rfind("fell", 0) == 0;
    const bool lost = r.plant_status.rfind("stream lost", 0) == 0;
    sr.status(r.plant_ok ? (si.ended_at_apex ? StrideC::STATUS_OK : StrideC::STATUS_TIMEOUT)
              : fell     ? StrideC::STATUS_FELL
              : lost     ? StrideC::STATUS_TIMEOUT
                         : StrideC::STATUS_ERROR);
    sr.message(r.plant_ok ? si.end_reason : r.plant_status);
    std::vector<double> times;  // StrideResult: since touchdown (stride start if none)
    const double td = si.t_touchdown_s >= 0.0 ? si.t_touchdown_s : 0.0;
    for (double t : problem.outputTimes()) times.push_back(t - td);
    sr.output_times_s(times);
    sr.t_touchdown_s(si.t_touchdown_s);
    sr.t_takeoff_s(si.t_takeoff_s);
    sr.cot(r.cot);
    sr.mae(r.mae);
    std::vector<double> ref(problem.reference().data(),
                            problem.reference().data() + problem.reference().size());
    for (int k = 0; k < problem.numInstances(); ++k)
      ref[static_cast<std::size_t>(kNumOutputs * k)] -= problem.initialState()[0];
    sr.reference(ref);       // x relative to the stride start, as learned
    sr.outputs(si.outputs);  // x relative to the stride start
    stride_pub_->publish(sr);
    // Persist the weights of every stride (off the stride's critical path: a writer thread),
    // so even a killed learner leaves its last weights; the kept ones are written at the end.
    {
      std::lock_guard<std::mutex> lock(wmu);
      pending_w = si.weights;
    }
    wcv.notify_one();
    char buf[256];
    if (r.plant_ok) {
      std::snprintf(buf, sizeof buf,
                    "stride %d: mae %.4e wmae %.4e dist %.3f m T %.3f s (%s) wall %.2f s %s",
                    r.iteration, r.mae, r.weighted_mae, r.distance_m, r.stride_time_s,
                    si.end_reason.c_str(), r.wall_s, progress.tag(r.iteration + 1).c_str());
    } else {
      std::snprintf(buf, sizeof buf, "stride %d: %s (dist %.3f m) %s", r.iteration,
                    r.plant_status.c_str(), r.distance_m, progress.tag(r.iteration + 1).c_str());
    }
    status(StatusC::STATE_RUNNING, static_cast<std::uint32_t>(r.iteration), r.mae,
           std::isfinite(best) ? best : 0.0, r.cot, si.weights, buf);
    std::printf("%s\n", buf);
    std::fflush(stdout);
  };
  ContinuousOutcome out;
  std::string failure;
  try {
    out = runContinuous(problem, model, plant, opt);
  } catch (const std::exception& e) {  // no stream / not standing / interrupted at start
    failure = e.what();
  }
  csv.close();
  plant.stopCommands();
  {
    std::lock_guard<std::mutex> lock(wmu);
    wstop = true;
  }
  wcv.notify_one();
  writer.join();  // before the final weights are written
  const bool interrupted = plant.interrupted() || services::shutdownRequested();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!failure.empty()) {
    status(interrupted ? StatusC::STATE_STOPPED : StatusC::STATE_FAILED, 0, 0, 0, 0, {}, failure);
    std::fprintf(stderr, "pronk-learner: %s\n", failure.c_str());
    if (opt.initial_weights)
      writeWeightsJson(a_.out + "/weights.json", problem, *opt.initial_weights, "continuous",
                       note + ", unchanged");
    letReadersCatchUp();
    return interrupted ? 0 : 1;
  }
  // On a stop (fall, divergence, NaN, interrupt) the library reverts to the best weights.
  const std::string st_name = interrupted ? std::string("interrupted") : toString(out.status);
  writeWeightsJson(a_.out + "/weights.json", problem, out.final_weights, "continuous",
                   note + ", status " + st_name);
  writeWeightsJson(a_.out + "/weights_best.json", problem, out.best_weights, "continuous",
                   note + ", best");
  // The terrain is unknown to the learner: terrain_z_m 0 (flat assumed).
  writeComPathCsv(a_.out + "/com_path.csv", out.t_s, out.x);
  const IterationRecord* last_ok = lastPlantOk(out.history);
  const int falls = plant.falls();
  ContinuousSummary sum;
  sum.plan_case = plan.case_name;
  sum.status = st_name;
  sum.weights_in = a_.weights_in;
  sum.falls = falls;
  sum.wall_s = wall;
  nlohmann::json s = continuousSummaryJson(out, sum);
  s["transport"] = "dds";
  s["h_in"] = a_.h_in;
  s["strides_ended_at_apex"] = apex_strides;
  s["first_mae"] = out.history.empty() ? std::nan("") : out.history.front().mae;
  s["best_mae"] = std::isfinite(best) ? best : std::nan("");
  s["plant_time_s"] = out.t_s.empty() ? 0.0 : out.t_s.back() - out.t_s.front();
  writeJsonFile(a_.out + "/summary.json", s);
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "continuous (DDS): %s after %zu strides, distance %.3f m, falls %d, final mae "
                "%.4e, %.1f s",
                st_name.c_str(), out.history.size(), out.distance_m, falls,
                last_ok ? last_ok->mae : std::nan(""), wall);
  const std::uint8_t st = finalLearningState(out.status, interrupted);
  std::vector<double> wv(out.final_weights.data(),
                         out.final_weights.data() + out.final_weights.size());
  status(st, static_cast<std::uint32_t>(out.history.empty() ? 0 : out.history.back().iteration),
         last_ok ? last_ok->mae : 0.0, std::isfinite(best) ? best : 0.0,
         last_ok ? last_ok->cot : 0.0, wv, buf);
  std::printf("%s\n", buf);
  letReadersCatchUp();
  if (interrupted) return 0;
  return (falls == 0 && out.status == LearnStatus::kCompleted) ? 0 : 1;
}

}  // namespace pronk::learner
