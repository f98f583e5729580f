#include "learner_node.hpp"

#include "pronk/common/archive_yaml.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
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

#include "dds_episodic_plant.hpp"

namespace pronk::learner {
namespace {

using namespace pronk::learner;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace StatusC = pronk_msgs::msg::LearningStatus_Constants;
namespace StrideC = pronk_msgs::msg::StrideResult_Constants;
using EpisodeClient = DdsEpisodicPlant::EpisodeClient;

std::vector<double> flatten(const std::vector<SagittalState>& v) {
  std::vector<double> out;
  for (const auto& s : v) out.insert(out.end(), s.begin(), s.end());
  return out;
}

}  // namespace

std::uint8_t finalLearningState(LearnStatus status, bool interrupted) {
  if (interrupted) return StatusC::STATE_STOPPED;
  if (status == LearnStatus::kCompleted) return StatusC::STATE_CONVERGED;
  if (status == LearnStatus::kPlantFailed) return StatusC::STATE_FAILED;
  return StatusC::STATE_STOPPED;
}

void LearnerNode::letReadersCatchUp() {
  status_pub_->waitForSubscriptions(1, 100ms);
  std::this_thread::sleep_for(300ms);
}

LearnerNode::LearnerNode(const LearnerArgs& args) : a_(args), node_("learner") {
  status_pub_ = node_.createPublisher<pronk_msgs::msg::LearningStatus>("/pronk/learning_status",
                                                                       services::Qos::Default());
  ff_pub_ = node_.createPublisher<pronk_msgs::msg::FeedforwardProfile>("/pronk/feedforward",
                                                                       services::Qos::Latched());
  stride_pub_ = node_.createPublisher<pronk_msgs::msg::StrideResult>("/pronk/stride_result",
                                                                     services::Qos::Default());
}

void LearnerNode::status(std::uint8_t state, std::uint32_t iteration, double mae, double best,
                         double cot, const std::vector<double>& weights,
                         const std::string& message) {
  pronk_msgs::msg::LearningStatus m;
  m.stamp(services::now());
  m.mode(a_.continuous ? "continuous" : "episodic");
  m.state(state);
  m.iteration(iteration);
  m.max_iterations(static_cast<std::uint32_t>(a_.iterations));
  m.mae(mae);
  m.best_mae(best);
  m.cot(cot);
  m.weights(weights);
  m.message(message);
  status_pub_->publish(m);
  node_.logger().info("status " + std::to_string(state) + " it " + std::to_string(iteration) +
                      ": " + message);
}

void LearnerNode::publishFeedforward(const FeedforwardProfile& p, std::uint64_t id) {
  pronk_msgs::msg::FeedforwardProfile m = services::toMsg(p);
  m.stamp(services::now());
  m.profile_id(id);
  m.time_origin(pronk_msgs::msg::FeedforwardProfile_Constants::TIME_ORIGIN_EPISODE_START);
  ff_pub_->publish(m);
}

std::vector<std::string> LearnerNode::discoverWorkers() {
  node_.logger().info("discovering episode workers /pronk/sim/episode*");
  std::set<std::string> found;
  const auto deadline = Clock::now() + std::chrono::duration<double>(a_.wait_s);
  Clock::time_point first{};
  while (!services::shutdownRequested()) {
    for (const services::EndpointInfo& e : node_.context().graph().endpoints()) {
      if (!e.is_writer || services::ddsTopicKind(e.dds_topic) != 'r') continue;
      if (e.ros_name.rfind("/pronk/sim/episode", 0) != 0) continue;
      if (e.dds_type.find("Episode_Response") == std::string::npos) continue;
      if (found.insert(e.ros_name).second && found.size() == 1) first = Clock::now();
    }
    const auto now = Clock::now();
    if (!found.empty() && now - first >= std::chrono::duration<double>(a_.discover_s)) break;
    if (now > deadline) break;
    services::waitForShutdown(100ms);
  }
  std::string list;
  for (const auto& f : found) list += (list.empty() ? "" : ", ") + f;
  node_.logger().info("discovered " + std::to_string(found.size()) + " worker(s): " + list);
  return {found.begin(), found.end()};
}

std::optional<Plan> LearnerNode::reference() {
  if (!a_.plan.empty()) return readPlanFile(a_.plan);
  std::mutex mu;
  std::optional<pronk_msgs::msg::Plan> got;
  auto sub = node_.createSubscription<pronk_msgs::msg::Plan>(a_.reference, services::Qos::Latched(),
                                                             [&](const pronk_msgs::msg::Plan& m) {
                                                               std::lock_guard<std::mutex> lock(mu);
                                                               got = m;
                                                             });
  node_.logger().info("waiting for the reference on " + a_.reference);
  const auto deadline = Clock::now() + std::chrono::duration<double>(a_.wait_s);
  while (Clock::now() < deadline && !services::shutdownRequested()) {
    {
      std::lock_guard<std::mutex> lock(mu);
      if (got) return services::fromMsg(*got);  // boundary check: sizes, finiteness, validate()
    }
    services::waitForShutdown(50ms);
  }
  return std::nullopt;
}

int LearnerNode::run() {
  status(StatusC::STATE_IDLE, 0, 0, 0, 0, {}, "waiting for the reference");
  std::optional<Plan> plan_opt;
  try {
    plan_opt = reference();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk-learner: bad reference: %s\n", e.what());
    status(StatusC::STATE_FAILED, 0, 0, 0, 0, {}, std::string("bad reference: ") + e.what());
    return 2;
  }
  if (!plan_opt) {
    const std::string why = services::shutdownRequested()
                                ? "interrupted while waiting for the reference"
                                : "no reference on " + a_.reference;
    status(services::shutdownRequested() ? StatusC::STATE_STOPPED : StatusC::STATE_FAILED, 0, 0, 0,
           0, {}, why);
    std::fprintf(stderr, "pronk-learner: %s\n", why.c_str());
    return services::shutdownRequested() ? 0 : 1;
  }
  const Plan plan = *plan_opt;
  std::vector<std::string> learner_sets, sim_sets;
  pronk::cfg::splitSets(a_.sets, "sim.", learner_sets, sim_sets);
  FilcConfig cfg = loadFilcConfig(a_.config, learner_sets);
  const FilcProblem problem(plan, cfg);  // throws std::invalid_argument if nodes do not fit
  // Plant config (joint gains, fall limits, mass): --sim-config, else the learner config's
  // sim_config (relative to the source tree), else sim/config/default.yaml, as pronk-learn.
  std::string sim_path = a_.sim_config;
  if (sim_path.empty()) {
    const std::string rel = cfg.sim_config.empty() ? "sim/config/default.yaml" : cfg.sim_config;
    sim_path = rel.front() == '/' ? rel : pronk::dataPath(rel);
  }
  sim::SimConfig sim_cfg = sim::loadSimConfig(sim_path, sim_sets);
  sim_cfg.outputs.point = cfg.output_point == "com" ? sim::OutputConfig::Point::kCenterOfMass
                                                    : sim::OutputConfig::Point::kTrunkOrigin;
  // The configs as used, beside the outputs (docs/learner.md "Outputs").
  std::filesystem::create_directories(a_.out);
  pronk::cfg::writeResolved(a_.out + "/config.resolved.yaml", FilcFile{cfg},
                            pronk::cfg::provenance(a_.config, learner_sets));
  pronk::cfg::writeResolved(a_.out + "/sim_config.resolved.yaml", sim_cfg,
                            pronk::cfg::provenance(sim_path, sim_sets) +
                                "\noutputs.point: the learner config's output_point");
  node_.logger().info("plant config " + sim_path + ", outputs at the " +
                      (cfg.output_point == "com" ? "whole-body CoM" : "trunk origin") +
                      " (the plant must report this point)");
  if (a_.continuous) return runContinuousMode(plan, cfg, problem, sim_cfg);
  return runEpisodicMode(plan, cfg, problem, sim_cfg);
}

int LearnerNode::runEpisodicMode(const Plan& plan, const FilcConfig& cfg,
                                 const FilcProblem& problem, const sim::SimConfig& sim_cfg) {
  if (cfg.output_point == "com")
    node_.logger().warn(
        "output_point com: the episode workers must run a sim config with outputs.point com "
        "(Episode.srv does not carry the point)");

  // Workers: one wait (--wait-s) for the whole set; a worker missing then may still join
  // later (the plant watches the graph), a run starts with at least one.
  std::vector<std::shared_ptr<EpisodeClient>> clients;
  std::vector<std::string> wanted = a_.workers;
  if (wanted.size() == 1 && wanted[0] == "auto") wanted = discoverWorkers();
  for (const auto& w : wanted) clients.push_back(node_.createClient<pronk::srv::Episode>(w));
  std::vector<bool> live(wanted.size(), false);
  {
    const auto deadline = Clock::now() + std::chrono::duration<double>(a_.wait_s);
    std::size_t n_live = 0;
    while (n_live < wanted.size() && Clock::now() < deadline && !services::shutdownRequested()) {
      for (std::size_t w = 0; w < wanted.size(); ++w) {
        if (!live[w] && clients[w]->waitForService(0ns)) {
          live[w] = true;
          ++n_live;
        }
      }
      if (n_live < wanted.size()) services::waitForShutdown(50ms);
    }
  }
  std::vector<std::string> found;
  for (std::size_t w = 0; w < wanted.size(); ++w) {
    if (live[w])
      found.push_back(wanted[w]);
    else
      node_.logger().warn("episode service " + wanted[w] +
                          " not found within --wait-s; it may join later");
  }
  if (found.empty()) {
    status(StatusC::STATE_FAILED, 0, 0, 0, 0, {}, "no episode service found");
    std::fprintf(stderr, "pronk-learner: no episode service found\n");
    return services::shutdownRequested() ? 0 : 1;
  }
  std::string found_list;
  for (const auto& f : found) found_list += (found_list.empty() ? "" : ",") + f;
  node_.logger().info("using " + std::to_string(found.size()) + " of " +
                      std::to_string(wanted.size()) + " worker(s): " + found_list);

  std::filesystem::create_directories(a_.out);
  writePlanFile(plan, a_.out + "/reference_plan.json");  // the reference actually used
  auto seconds = [](double s) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
  };
  DdsEpisodicPlant dds_plant(node_, clients, wanted, live, sim_cfg, seconds(a_.call_timeout_s),
                             seconds(a_.wait_s), a_.in_flight);
  DdsEpisodicPlant& plant = dds_plant;
  MeteredEpisodicPlant metered(dds_plant, "H identification");

  const auto t0 = Clock::now();
  const double cpu0 = processCpuSeconds();
  status(StatusC::STATE_RUNNING, 0, 0, 0, 0, {},
         "identifying H on " + std::to_string(clients.size()) + " worker(s)");
  LiftedModel model;
  try {
    model = identifyLiftedModel(problem, metered);
  } catch (const std::exception& e) {
    const bool intr = services::shutdownRequested();
    status(intr ? StatusC::STATE_STOPPED : StatusC::STATE_FAILED, 0, 0, 0, 0, {},
           std::string("H identification failed: ") + e.what());
    std::fprintf(stderr, "pronk-learner: H identification failed: %s\n", e.what());
    return intr ? 0 : 1;
  }
  model.source = "pronk-sim-node episode service (" + found_list + "), plan " + plan.case_name;
  saveLiftedModel(model, a_.out + "/H.json");
  const double t_ident = std::chrono::duration<double>(Clock::now() - t0).count();
  const Eigen::MatrixXd L = learningGain(problem, model);
  const ConvergenceReport conv = convergenceReport(L, model.H, problem.wDiagonal());
  {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "H identified: %d episodes in %.3f s; rho(I - L H) = %.9f, cond(H) = %.3g",
                  model.episodes, t_ident, conv.spectral_radius, conv.h_condition);
    status(StatusC::STATE_RUNNING, 0, 0, 0, 0, {}, buf);
  }

  // Open-loop baseline (plan torques, no learning), one episode; not part of the learning.
  double ol_mae = std::nan("");
  metered.setPhase("open loop");
  const PlantResult ol = runOpenLoop(problem, metered, false);
  if (ol.outputs.size() == problem.outputTimes().size())
    ol_mae = meanAbsoluteError(problem.reference() - problem.stack(ol.outputs));
  status(StatusC::STATE_RUNNING, 0, std::isfinite(ol_mae) ? ol_mae : 0.0, 0, ol.cot, {},
         "open loop (plan torques): mae " + std::to_string(ol_mae) + " (" + ol.status + ")");

  LearningCsv csv(a_.out + "/learning.csv", /*energy_audit=*/true);  // from the Episode replies
  double best = std::numeric_limits<double>::infinity();
  EpisodicOptions opt;
  opt.iterations = a_.iterations;
  opt.record_final_trajectory = false;
  const pronk::Progress progress(a_.iterations);
  opt.on_phase = [&](const std::string& name) { metered.setPhase(name); };
  opt.on_iteration = [&](const IterationRecord& r) {
    csv.write(r);
    const FeedforwardProfile prof = plant.lastProfile();
    const PlantResult res = plant.lastResult();
    if (r.plant_ok && std::isfinite(r.mae)) best = std::min(best, r.mae);
    publishFeedforward(prof, static_cast<std::uint64_t>(r.iteration));
    pronk_msgs::msg::StrideResult sr;
    sr.stamp(services::now());
    sr.iteration(static_cast<std::uint32_t>(r.iteration));
    sr.profile_id(static_cast<std::uint64_t>(r.iteration));
    const bool timeout = r.plant_status.rfind("timeout", 0) == 0;
    const bool fell = r.plant_status.rfind("fell", 0) == 0;
    const bool notd = r.plant_status.rfind("no_touchdown", 0) == 0;
    sr.status(r.plant_ok ? StrideC::STATUS_OK
              : timeout  ? StrideC::STATUS_TIMEOUT
              : fell     ? StrideC::STATUS_FELL
              : notd     ? StrideC::STATUS_NO_TOUCHDOWN
                         : StrideC::STATUS_ERROR);
    sr.message(r.plant_ok ? "" : r.plant_status);
    std::vector<double> times;
    for (double t : problem.outputTimes()) times.push_back(t - plant.lastTouchdown());
    sr.output_times_s(times);
    sr.outputs(flatten(res.outputs));
    sr.reference(std::vector<double>(problem.reference().data(),
                                     problem.reference().data() + problem.reference().size()));
    sr.t_touchdown_s(plant.lastTouchdown());
    sr.t_takeoff_s(plant.lastTakeoff());
    sr.cot(r.cot);
    sr.mae(r.mae);
    stride_pub_->publish(sr);
    char buf[160];
    if (r.plant_ok) {
      std::snprintf(buf, sizeof buf, "iteration %d: mae %.4e cot %.3f wall %.2f s %s", r.iteration,
                    r.mae, r.cot, r.wall_s, progress.tag(r.iteration + 1).c_str());
    } else {
      std::snprintf(buf, sizeof buf, "iteration %d: episode failed: %s %s", r.iteration,
                    r.plant_status.c_str(), progress.tag(r.iteration + 1).c_str());
    }
    status(StatusC::STATE_RUNNING, static_cast<std::uint32_t>(r.iteration), r.mae,
           std::isfinite(best) ? best : 0.0, r.cot, prof.weights, buf);
  };
  const EpisodicOutcome out = runEpisodic(problem, model, metered, opt, t_ident);
  csv.close();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double cpu = processCpuSeconds() - cpu0;
  const bool interrupted = services::shutdownRequested();

  const std::string status_name = interrupted ? std::string("interrupted") : toString(out.status);
  writeWeightsJson(
      a_.out + "/weights.json", problem, out.final_weights, "episodic",
      "pronk-learner episodic (DDS), plan case '" + plan.case_name + "', status " + status_name);
  publishFeedforward(problem.profile(out.final_weights),
                     static_cast<std::uint64_t>(out.history.size()));

  // Last iteration with a plant result (an interrupted or failed episode has no MAE).
  IterationRecord last = out.history.back();
  for (auto it = out.history.rbegin(); it != out.history.rend(); ++it) {
    if (it->plant_ok) {
      last = *it;
      break;
    }
  }
  EpisodicSummary sum;
  sum.plan_case = plan.case_name;
  sum.status = status_name;
  sum.last_iteration_mae = last.mae;
  sum.open_loop_mae = ol_mae;
  sum.open_loop_cot = ol.cot;
  sum.open_loop_energy_audit = ol.energy_audit;  // from the sim node's Episode reply
  sum.add_nominal = cfg.add_nominal;
  sum.convergence = conv;
  sum.h_identification_wall_s = t_ident;
  sum.total_wall_s = wall;
  sum.total_cpu_s = cpu;  // this process only; the workers' CPU is theirs
  sum.phases = metered.phases();
  nlohmann::json s = episodicSummaryJson(out, sum);
  s["transport"] = "dds";
  s["workers"] = plant.liveWorkers();  // live at the end
  s["workers_configured"] = wanted;
  s["workers_at_start"] = found;
  nlohmann::json ev = nlohmann::json::array();
  for (const auto& e : plant.events())
    ev.push_back({{"worker", e.worker},
                  {"event", e.event},
                  {"t_s", e.t_s},
                  {"t_monotonic_s", e.t_monotonic_s}});
  s["worker_events"] = ev;
  s["episodes_redispatched"] = plant.redispatched();
  s["iteration0_mae"] = out.history.front().mae;
  s["episode_calls"] = plant.calls();
  s["requests_in_flight_per_worker"] = a_.in_flight;
  {
    const auto [call_s, worker_s] = plant.callAndWorkerSeconds();
    s["episode_call_s"] = call_s;      // learner side, summed over answered calls
    s["worker_episode_s"] = worker_s;  // the workers' handler time, summed
    const auto [busy_s, span_s] = plant.batchBusyAndSpanSeconds();
    s["batch_worker_busy_s"] = busy_s;  // identification batches, per worker: handler time
    s["batch_worker_span_s"] = span_s;  // .. and first request sent to last reply taken
  }
  writeJsonFile(a_.out + "/summary.json", s);

  std::vector<double> wv(out.final_weights.data(),
                         out.final_weights.data() + out.final_weights.size());
  char buf[256];
  std::snprintf(
      buf, sizeof buf, "%s after %zu iterations: last mae %.4e, best mae %.4e, %.2f s (%ld calls)",
      status_name.c_str(), out.history.size(), last.mae, out.best_mae, wall, plant.calls());
  const std::uint8_t st = finalLearningState(out.status, interrupted);
  status(st, static_cast<std::uint32_t>(last.iteration), last.mae, out.best_mae, last.cot, wv, buf);
  std::printf("%s\n", buf);
  std::printf("%s", formatPhaseTable(metered.phases(), wall, cpu).c_str());
  letReadersCatchUp();
  if (interrupted) return 0;
  return out.status == LearnStatus::kCompleted ? 0 : 1;
}

}  // namespace pronk::learner
