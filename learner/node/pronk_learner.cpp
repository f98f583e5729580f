// pronk-learner: fILC over DDS (docs/learner.md, section "DDS process").
//
//   pronk-learner [--plan FILE | --reference /pronk/reference] --iterations N --out DIR
//                 [--workers /pronk/sim/episode,/pronk/sim/episode_1] [--config FILE]
//                 [--sim-config FILE] [--call-timeout-s S] [--wait-s S]
//   pronk-learner --continuous --h-in H.json [--weights-in W.json] --iterations N --out DIR
//                 [--plan FILE | --reference TOPIC] [--config FILE] [--sim-config FILE]
//                 [--settle-s S] [--stand-timeout-s S] [--stream-timeout-s S]
//                 [--command-rate-hz R]
//
// Continuous mode learns stride by stride through the streaming topics of a running plant
// (pronk-sim-node realtime or pronk-hw-bridge): DdsContinuousPlant (dds_continuous_plant.hpp)
// implements ilc::ContinuousPlant and the library's runContinuous drives it.
//
// The plant is the sim's episode service: one Client per worker service
// (`pronk-sim-node episode --service NAME`), one simulation per episode, H identification
// spread over the live workers in threads (one outstanding call per worker), learning
// iterations on the first free live worker. Workers are watched through graph discovery:
// a lost worker (e.g. kill -9) is detected within ~1 s, its episode re-dispatched, and it
// rejoins when it comes back; summary.json lists the live set and the events. Publishes
// /pronk/learning_status (every iteration), /pronk/feedforward (latched, current profile) and
// /pronk/stride_result. Exit codes: 0 completed or interrupted (SIGINT/SIGTERM, best weights kept),
// 1 learning stopped / plant failure / no worker, 2 bad input.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "pronk/common/cli_args.hpp"
#include "pronk/common/config.hpp"
#include "pronk/common/data_dir.hpp"
#include "pronk/common/plan.hpp"
#include "pronk/common/progress.hpp"
#include "pronk/ilc/config.hpp"
#include "pronk/ilc/filc.hpp"
#include "pronk/ilc/learning.hpp"
#include "pronk/ilc/metered_plant.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/runtime/convert.hpp"
#include "pronk/runtime/runtime.hpp"
#include "pronk/sim/episode.hpp"

#include "dds_continuous_plant.hpp"
#include "pronk/runtime/ros_args.hpp"

namespace {

using namespace pronk;
using namespace pronk::ilc;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using EpisodeReq = pronk_msgs::srv::Episode_Request;
using EpisodeRes = pronk_msgs::srv::Episode_Response;
using EpisodeClient = rt::Client<pronk::srv::Episode>;
namespace ResC = pronk_msgs::srv::Episode_Response_Constants;
namespace StatusC = pronk_msgs::msg::LearningStatus_Constants;
namespace StrideC = pronk_msgs::msg::StrideResult_Constants;

const char* kUsage =
    "usage: pronk-learner --out DIR [--iterations N] [options]\n"
    "  --plan FILE             reference plan (default: wait for latched /pronk/reference)\n"
    "  --reference TOPIC       reference topic (default /pronk/reference)\n"
    "  --workers LIST|auto     comma-separated episode services, or auto (default): every\n"
    "                          service /pronk/sim/episode* that graph discovery finds\n"
    "  --discover-s S          auto: keep discovering this long after the first worker (default "
    "2)\n"
    "  --iterations N          learning iterations (default 150)\n"
    "  --config FILE           learner YAML (default learner/config/episodic.yaml)\n"
    "  --sim-config FILE       sim YAML for the joint PD gains (default: the learner config's\n"
    "                          sim_config, else sim/config/default.yaml)\n"
    "  --call-timeout-s S      timeout of one episode call (default 30)\n"
    "  --wait-s S              wait for the reference, once for the whole worker set, and\n"
    "                          for a live worker when all are lost (default 60)\n"
    "  --in-flight N           requests outstanding per worker, 1..8 (default 2: the next one\n"
    "                          waits at the worker while it simulates)\n"
    "continuous mode (streaming topics of pronk-sim-node realtime / pronk-hw-bridge):\n"
    "  --continuous            learn stride by stride on the running robot (default 110 strides)\n"
    "  --h-in FILE             H.json (pronk.ilc_model/1, e.g. from pronk-learn --continuous)\n"
    "  --weights-in FILE       initial weights (pronk.ilc_weights/1)\n"
    "  --settle-s S            standstill before the first stride, plant time (default 1.5)\n"
    "  --stand-timeout-s S     wall time to wait for the stream and standstill (default 60)\n"
    "  --stream-timeout-s S    longest tolerated gap of /pronk/base_state, wall (default 5)\n"
    "  --command-rate-hz R     hold command (sim config PD) rate, 0 = none (default 100)\n"
    "  (--config default learner/config/continuous.yaml)\n";

struct Args {
  std::string plan, out, config, sim_config, reference = "/pronk/reference";
  std::vector<std::string> workers{"auto"};
  double discover_s = 2.0;
  int iterations = -1;  // default 150 episodic, 110 continuous
  double call_timeout_s = 30.0;
  double wait_s = 60.0;
  int in_flight = 2;
  bool continuous = false;
  std::string h_in, weights_in;
  double settle_s = 1.5, stand_timeout_s = 60.0, stream_timeout_s = 5.0, command_rate_hz = 100.0;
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
    else if (f == "--reference")
      a.reference = value();
    else if (f == "--out")
      a.out = value();
    else if (f == "--config")
      a.config = value();
    else if (f == "--sim-config")
      a.sim_config = value();
    else if (f == "--iterations") {
      const double n = parseDoubleArg(f, value(), 1, 100000);
      if (n != std::floor(n)) throw UsageError("--iterations: expected an integer");
      a.iterations = static_cast<int>(n);
    } else if (f == "--call-timeout-s")
      a.call_timeout_s = parseDoubleArg(f, value(), 0.1, 3600);
    else if (f == "--wait-s")
      a.wait_s = parseDoubleArg(f, value(), 0.1, 3600);
    else if (f == "--in-flight")
      a.in_flight = static_cast<int>(parseIntArg(f, value(), 1, 8));
    else if (f == "--discover-s")
      a.discover_s = parseDoubleArg(f, value(), 0.0, 600);
    else if (f == "--workers") {
      a.workers.clear();
      std::stringstream ss(value());
      std::string w;
      while (std::getline(ss, w, ',')) {
        if (!w.empty()) a.workers.push_back(w);
      }
      if (a.workers.empty()) throw UsageError("--workers: empty list");
      if (a.workers.size() > 1 &&
          std::find(a.workers.begin(), a.workers.end(), "auto") != a.workers.end())
        throw UsageError("--workers: 'auto' cannot be combined with service names");
    } else if (f == "--continuous") {
      a.continuous = true;
    } else if (f == "--h-in") {
      a.h_in = value();
    } else if (f == "--weights-in") {
      a.weights_in = value();
    } else if (f == "--settle-s") {
      a.settle_s = parseDoubleArg(f, value(), 0.0, 60);
    } else if (f == "--stand-timeout-s") {
      a.stand_timeout_s = parseDoubleArg(f, value(), 0.1, 3600);
    } else if (f == "--stream-timeout-s") {
      a.stream_timeout_s = parseDoubleArg(f, value(), 0.1, 600);
    } else if (f == "--command-rate-hz") {
      a.command_rate_hz = parseDoubleArg(f, value(), 0, 1000);
    } else if (f == "--help" || f == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else {
      throw UsageError("unknown argument '" + f + "'");
    }
  }
  if (a.out.empty()) throw UsageError("--out: required");
  if (a.continuous && a.h_in.empty())
    throw UsageError("--continuous: needs --h-in H.json (H identified in simulation)");
  if (!a.continuous && (!a.h_in.empty() || !a.weights_in.empty()))
    throw UsageError("--h-in / --weights-in: only with --continuous");
  if (a.iterations < 0) a.iterations = a.continuous ? 110 : 150;
  if (a.config.empty())
    a.config = pronk::dataPath(a.continuous ? "learner/config/continuous.yaml"
                                            : "learner/config/episodic.yaml");
  return a;
}

/// EpisodicPlant on the sim's episode services (one Client per worker). Episode.srv output times
/// are since the episode start, as the library's: one simulation per episode, outputs exactly at
/// the requested times, the detected touchdown comes back in the reply.
///
/// Workers are watched through the runtime's graph discovery (a worker leaves the graph when its
/// participant lease expires: `pronk-sim-node episode` announces 1 s). A lost worker's in-flight
/// call is abandoned at once and its episode re-dispatched to a live worker; a worker that
/// reappears rejoins. Episodes are deterministic, so the result does not depend on which worker
/// ran which episode.
class DdsEpisodicPlant final : public EpisodicPlant {
 public:
  struct WorkerEvent {
    std::string worker, event;  // "lost" | "rejoined" | "timeout"
    double t_s;                 // since the plant was created (wall)
    double t_monotonic_s;       // CLOCK_MONOTONIC (steady_clock), comparable across processes
  };

  DdsEpisodicPlant(rt::Node& node, std::vector<std::shared_ptr<EpisodeClient>> clients,
                   std::vector<std::string> service_names, std::vector<bool> live,
                   const sim::SimConfig& sim_cfg, std::chrono::nanoseconds timeout,
                   std::chrono::nanoseconds no_worker_wait, int in_flight)
      : node_(node),
        clients_(std::move(clients)),
        service_names_(std::move(service_names)),
        live_(clients_.size()),
        timed_out_(clients_.size()),
        timeout_(timeout),
        no_worker_wait_(no_worker_wait),
        in_flight_(static_cast<std::size_t>(in_flight)),
        t0_(Clock::now()) {
    for (std::size_t w = 0; w < clients_.size(); ++w) {
      live_[w] = live[w];
      timed_out_[w] = false;
    }
    kp_ = sim_cfg.kp_default;
    kd_ = sim_cfg.kd_default;
    q_ref_ = sim::EpisodeRequest{}.q_ref;
    monitor_ = std::thread([this] { monitor(); });
  }

  ~DdsEpisodicPlant() override {
    {
      std::lock_guard<std::mutex> lock(state_mu_);
      stop_ = true;
    }
    state_cv_.notify_all();
    monitor_.join();
  }

  PlantResult run(const EpisodeSpec& spec) override {
    PlantResult r = std::move(dispatch({spec}).front());
    std::lock_guard<std::mutex> lock(last_mu_);
    last_profile_ = spec.profile;
    last_result_ = r;
    return r;
  }

  std::vector<PlantResult> runBatch(const std::vector<EpisodeSpec>& specs) override {
    std::vector<PlantResult> r = dispatch(specs);
    if (!specs.empty() && !r.empty()) {
      // specs[0] is an identification's d episode; the next iteration may reuse it
      // (LiftedModel::d_run) without calling run(), so it is the "last" episode then.
      std::lock_guard<std::mutex> lock(last_mu_);
      last_profile_ = specs.front().profile;
      last_result_ = r.front();
    }
    return r;
  }

  int concurrency() const override { return static_cast<int>(clients_.size()); }

  FeedforwardProfile lastProfile() const {
    std::lock_guard<std::mutex> lock(last_mu_);
    return last_profile_;
  }
  PlantResult lastResult() const {
    std::lock_guard<std::mutex> lock(last_mu_);
    return last_result_;
  }
  double lastTouchdown() const { return last_td_.load(); }
  double lastTakeoff() const { return last_to_.load(); }
  long calls() const { return calls_.load(); }
  long redispatched() const { return redispatched_.load(); }
  std::vector<std::string> liveWorkers() const {
    std::vector<std::string> out;
    for (std::size_t w = 0; w < clients_.size(); ++w)
      if (live_[w]) out.push_back(service_names_[w]);
    return out;
  }
  /// Sum over answered calls of the learner's call time (request sent .. reply taken, including
  /// the wait behind the other request in flight) and of the worker's own handler time.
  std::pair<double, double> callAndWorkerSeconds() const {
    std::lock_guard<std::mutex> lock(timing_mu_);
    return {call_s_, worker_s_};
  }
  std::vector<WorkerEvent> events() const {
    std::lock_guard<std::mutex> lock(state_mu_);
    return events_;
  }

 private:
  /// GUIDs of each worker's reply writers (rr/<name>Reply, Episode_Response) in the DDS graph.
  std::vector<std::set<std::string>> inGraph() const {
    std::vector<std::set<std::string>> present(clients_.size());
    for (const rt::EndpointInfo& e : node_.context().graph().endpoints()) {
      if (!e.is_writer || rt::ddsTopicKind(e.dds_topic) != 'r') continue;
      if (e.dds_type.find("Episode_Response") == std::string::npos) continue;
      for (std::size_t w = 0; w < clients_.size(); ++w)
        if (e.ros_name == service_names_[w]) present[w].insert(e.guid);
    }
    return present;
  }

  void event(std::size_t w, const std::string& what) {
    const auto now = Clock::now();
    WorkerEvent ev{service_names_[w], what, std::chrono::duration<double>(now - t0_).count(),
                   std::chrono::duration<double>(now.time_since_epoch()).count()};
    {
      std::lock_guard<std::mutex> lock(state_mu_);
      events_.push_back(ev);
    }
    state_cv_.notify_all();
    const std::string msg = names(w) + " " + what + " at t = " + std::to_string(ev.t_s) + " s";
    if (what == "rejoined")
      node_.logger().info(msg);
    else
      node_.logger().warn(msg);
  }

  /// Polls the graph every 50 ms: a live worker whose reply writer (by GUID, so a restarted
  /// process under the same name is told apart) left it is lost; a lost one that is back (and
  /// matched) rejoins. A worker that timed out while in the graph is not used again.
  void monitor() {
    std::vector<std::string> guid(clients_.size());  // the reply writer a live worker uses
    std::unique_lock<std::mutex> lock(state_mu_);
    while (!stop_) {
      lock.unlock();
      const std::vector<std::set<std::string>> present = inGraph();
      for (std::size_t w = 0; w < clients_.size(); ++w) {
        if (live_[w] && guid[w].empty() && !present[w].empty()) guid[w] = *present[w].begin();
        if (live_[w] && !guid[w].empty() && present[w].count(guid[w]) == 0) {
          live_[w] = false;
          guid[w].clear();
          event(w, "lost");
        } else if (!live_[w] && !timed_out_[w] && !present[w].empty() &&
                   clients_[w]->waitForService(0ns)) {
          guid[w] = *present[w].rbegin();
          live_[w] = true;
          event(w, "rejoined");
        }
      }
      lock.lock();
      state_cv_.wait_for(lock, 50ms, [&] { return stop_; });
    }
  }

  /// One thread per worker takes the next queued episode while its worker is live; an episode
  /// whose worker was lost mid-call goes back to the queue. Results in input order.
  std::vector<PlantResult> dispatch(const std::vector<EpisodeSpec>& specs) {
    std::vector<PlantResult> out(specs.size());
    std::mutex qmu;
    std::condition_variable qcv;
    std::vector<std::size_t> queue;
    for (std::size_t i = specs.size(); i-- > 0;) queue.push_back(i);
    std::size_t done = 0;
    auto no_worker_since = Clock::now();
    bool give_up = false;
    std::vector<std::thread> threads;
    // in_flight_ callers per worker: the next request is already queued at the worker while it
    // simulates, so it never idles during a reply's round trip (the worker runs them in turn).
    for (std::size_t slot = 0; slot < in_flight_ * clients_.size(); ++slot) {
      const std::size_t w = slot % clients_.size();
      threads.emplace_back([&, w] {
        for (;;) {
          std::size_t i;
          {
            std::unique_lock<std::mutex> lock(qmu);
            for (;;) {
              if (done == specs.size() || give_up) return;
              if (rt::shutdownRequested()) {
                give_up = true;
                qcv.notify_all();
                return;
              }
              bool any_live = false;
              for (std::size_t k = 0; k < clients_.size(); ++k) any_live = any_live || live_[k];
              if (any_live) {
                no_worker_since = Clock::now();
              } else if (Clock::now() - no_worker_since > no_worker_wait_) {
                give_up = true;  // no live worker for --wait-s: fail the remaining episodes
                qcv.notify_all();
                return;
              }
              if (live_[w] && !queue.empty()) break;
              qcv.wait_for(lock, 50ms);
            }
            i = queue.back();
            queue.pop_back();
          }
          bool lost = false;
          PlantResult r = callOn(w, specs[i], &lost);
          std::lock_guard<std::mutex> lock(qmu);
          if (lost) {
            queue.push_back(i);  // re-dispatch to a live worker
            ++redispatched_;
          } else {
            out[i] = std::move(r);
            ++done;
          }
          qcv.notify_all();
        }
      });
    }
    for (auto& t : threads) t.join();
    if (done < specs.size()) {
      const std::string why = rt::shutdownRequested()
                                  ? "interrupted"
                                  : "no live episode worker (all lost or timed out)";
      for (std::size_t i : queue) out[i] = failed(why);
    }
    return out;
  }

  static PlantResult failed(const std::string& why) {
    PlantResult r;
    r.ok = false;
    r.status = why;
    return r;
  }

  /// One call on worker w. *lost: the worker left the graph or timed out; the episode must be
  /// re-dispatched (the result is then meaningless).
  PlantResult callOn(std::size_t w, const EpisodeSpec& spec, bool* lost) {
    *lost = false;
    if (rt::shutdownRequested()) return failed("interrupted");
    EpisodeReq req;
    req.episode_id(next_id_++);
    for (int k = 0; k < kNumSagittalStates; ++k) req.initial_state()[k] = spec.x0[k];
    req.feedforward(rt::toMsg(spec.profile));
    req.feedforward().time_origin(
        pronk_msgs::msg::FeedforwardProfile_Constants::TIME_ORIGIN_EPISODE_START);
    for (int i = 0; i < kNumJoints; ++i) {
      req.kp()[i] = kp_[i];
      req.kd()[i] = kd_[i];
      req.q_ref()[i] = q_ref_[i];
    }
    req.duration_s(spec.duration_s);
    req.output_times_s(spec.output_times_s);  // since episode start, as the library's
    req.sample_dt_s(spec.record_trajectory ? 0.002 : 0.0);
    req.terrain_type(pronk_msgs::srv::Episode_Request_Constants::TERRAIN_FLAT);
    ++calls_;
    const auto t_call = Clock::now();
    const std::optional<EpisodeRes> res =
        clients_[w]->call(req, timeout_, [&] { return !live_[w] || rt::shutdownRequested(); });
    if (res) {
      std::lock_guard<std::mutex> lock(timing_mu_);
      call_s_ += std::chrono::duration<double>(Clock::now() - t_call).count();
      worker_s_ += res->wall_s();
    }
    if (!res) {
      if (rt::shutdownRequested()) return failed("interrupted");
      *lost = true;
      if (live_[w]) {          // still in the graph but silent for the whole call timeout
        timed_out_[w] = true;  // before live_ drops: the monitor must not let it rejoin
        if (live_[w].exchange(false)) event(w, "timeout");  // once for all its callers
      }
      return failed("lost: " + names(w));
    }
    if (res->episode_id() != req.episode_id())
      return failed("wrong episode_id in reply from " + names(w));
    if (res->status() == ResC::STATUS_INVALID_REQUEST)
      return failed("invalid_request: " + res->reason());
    if (res->status() == ResC::STATUS_NO_TOUCHDOWN) return failed("no_touchdown: " + res->reason());
    last_td_ = res->t_touchdown_s();
    last_to_ = res->t_takeoff_s();
    const bool ok = res->status() == ResC::STATUS_OK;
    PlantResult r;
    r.ok = ok && res->outputs().size() == 6 * spec.output_times_s.size();
    r.status =
        ok ? "ok"
           : (res->status() == ResC::STATUS_FELL ? "fell: " : "sim_failure: ") + res->reason();
    if (ok && !r.ok) r.status = "incomplete outputs from " + names(w);
    const auto& o = res->outputs();
    for (std::size_t k = 0; k + 5 < o.size(); k += 6) {
      SagittalState s{};
      for (int j = 0; j < 6; ++j) s[j] = o[k + j];
      for (double v : s) {
        if (!std::isfinite(v)) {
          r.ok = false;
          r.status = "non-finite output from " + names(w);
        }
      }
      r.outputs.push_back(s);
    }
    for (std::size_t i = 0; i < res->output_times_s().size() && i < spec.output_times_s.size();
         ++i) {
      if (res->output_times_s()[i] != spec.output_times_s[i]) {
        r.ok = false;
        r.status = "output time mismatch from " + names(w);
      }
    }
    r.energy_J = res->energy_j();
    r.cot = res->cot();
    r.distance_m = res->distance_m();
    r.duration_s = spec.duration_s;
    if (!r.outputs.empty()) r.final_state = r.outputs.back();
    const auto& st = res->sample_times_s();
    const auto& ss = res->sample_states();
    const auto& tq = res->sample_torques();
    if (ss.size() == 6 * st.size() && tq.size() == 4 * st.size()) {
      for (std::size_t i = 0; i < st.size(); ++i) {
        r.t_s.push_back(st[i]);
        SagittalState x{};
        SagittalInput u{};
        for (int j = 0; j < 6; ++j) x[j] = ss[6 * i + j];
        for (int j = 0; j < 4; ++j) u[j] = tq[4 * i + j];
        r.x.push_back(x);
        r.u_Nm.push_back(u);
      }
      if (!r.x.empty()) r.final_state = r.x.back();
    }
    return r;
  }

  std::string names(std::size_t w) const {
    return "worker " + std::to_string(w) + " (" + service_names_[w] + ")";
  }

  rt::Node& node_;
  std::vector<std::shared_ptr<EpisodeClient>> clients_;
  std::vector<std::string> service_names_;
  std::vector<std::atomic<bool>> live_;       // in the graph and not timed out
  std::vector<std::atomic<bool>> timed_out_;  // silent for a whole call timeout: not used again
  std::chrono::nanoseconds timeout_, no_worker_wait_;
  std::size_t in_flight_;  // outstanding calls per worker (--in-flight)
  Clock::time_point t0_;
  sim::JointArray kp_{}, kd_{}, q_ref_{};
  std::atomic<std::uint64_t> next_id_{1};
  std::atomic<long> calls_{0}, redispatched_{0};
  std::atomic<double> last_td_{-1.0}, last_to_{-1.0};
  mutable std::mutex last_mu_;
  mutable std::mutex timing_mu_;
  double call_s_ = 0.0, worker_s_ = 0.0;
  FeedforwardProfile last_profile_;
  PlantResult last_result_;
  mutable std::mutex state_mu_;
  std::condition_variable state_cv_;
  std::vector<WorkerEvent> events_;
  bool stop_ = false;
  std::thread monitor_;
};

std::vector<double> flatten(const std::vector<SagittalState>& v) {
  std::vector<double> out;
  for (const auto& s : v) out.insert(out.end(), s.begin(), s.end());
  return out;
}

/// LearningStatus state of a finished run: CONVERGED (completed), FAILED (plant failure),
/// STOPPED (diverged / NaN stop, or interrupted by a signal).
std::uint8_t finalState(LearnStatus status, bool interrupted) {
  if (interrupted) return StatusC::STATE_STOPPED;
  if (status == LearnStatus::kCompleted) return StatusC::STATE_CONVERGED;
  if (status == LearnStatus::kPlantFailed) return StatusC::STATE_FAILED;
  return StatusC::STATE_STOPPED;
}

void writeWeights(const std::string& path, const FilcProblem& p, const Eigen::VectorXd& alpha,
                  const std::string& note) {
  saveWeights(weightsFileFor(p, alpha, "episodic", note), path);
}

class Learner {
 public:
  explicit Learner(const Args& a) : a_(a), node_("learner") {
    status_pub_ = node_.createPublisher<pronk_msgs::msg::LearningStatus>("/pronk/learning_status",
                                                                         rt::Qos::Default());
    ff_pub_ = node_.createPublisher<pronk_msgs::msg::FeedforwardProfile>("/pronk/feedforward",
                                                                         rt::Qos::Latched());
    stride_pub_ = node_.createPublisher<pronk_msgs::msg::StrideResult>("/pronk/stride_result",
                                                                       rt::Qos::Default());
  }

  void status(std::uint8_t state, std::uint32_t iteration, double mae, double best, double cot,
              const std::vector<double>& weights, const std::string& message) {
    pronk_msgs::msg::LearningStatus m;
    m.stamp(rt::now());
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

  void publishFeedforward(const FeedforwardProfile& p, std::uint64_t id) {
    pronk_msgs::msg::FeedforwardProfile m = rt::toMsg(p);
    m.stamp(rt::now());
    m.profile_id(id);
    m.time_origin(pronk_msgs::msg::FeedforwardProfile_Constants::TIME_ORIGIN_EPISODE_START);
    ff_pub_->publish(m);
  }

  /// Every Episode service named /pronk/sim/episode* in the DDS graph (a server has a writer on
  /// "rr/<name>Reply"): waits up to --wait-s for the first, then --discover-s for more. Sorted.
  std::vector<std::string> discoverWorkers() {
    node_.logger().info("discovering episode workers /pronk/sim/episode*");
    std::set<std::string> found;
    const auto deadline = Clock::now() + std::chrono::duration<double>(a_.wait_s);
    Clock::time_point first{};
    while (!rt::shutdownRequested()) {
      for (const rt::EndpointInfo& e : node_.context().graph().endpoints()) {
        if (!e.is_writer || rt::ddsTopicKind(e.dds_topic) != 'r') continue;
        if (e.ros_name.rfind("/pronk/sim/episode", 0) != 0) continue;
        if (e.dds_type.find("Episode_Response") == std::string::npos) continue;
        if (found.insert(e.ros_name).second && found.size() == 1) first = Clock::now();
      }
      const auto now = Clock::now();
      if (!found.empty() && now - first >= std::chrono::duration<double>(a_.discover_s)) break;
      if (now > deadline) break;
      rt::waitForShutdown(100ms);
    }
    std::string list;
    for (const auto& f : found) list += (list.empty() ? "" : ", ") + f;
    node_.logger().info("discovered " + std::to_string(found.size()) + " worker(s): " + list);
    return {found.begin(), found.end()};
  }

  std::optional<Plan> reference() {
    if (!a_.plan.empty()) return readPlanFile(a_.plan);
    std::mutex mu;
    std::optional<pronk_msgs::msg::Plan> got;
    auto sub = node_.createSubscription<pronk_msgs::msg::Plan>(
        a_.reference, rt::Qos::Latched(), [&](const pronk_msgs::msg::Plan& m) {
          std::lock_guard<std::mutex> lock(mu);
          got = m;
        });
    node_.logger().info("waiting for the reference on " + a_.reference);
    const auto deadline = Clock::now() + std::chrono::duration<double>(a_.wait_s);
    while (Clock::now() < deadline && !rt::shutdownRequested()) {
      {
        std::lock_guard<std::mutex> lock(mu);
        if (got) return rt::fromMsg(*got);  // boundary check: sizes, finiteness, validate()
      }
      rt::waitForShutdown(50ms);
    }
    return std::nullopt;
  }

  int run() {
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
      const std::string why = rt::shutdownRequested()
                                  ? "interrupted while waiting for the reference"
                                  : "no reference on " + a_.reference;
      status(rt::shutdownRequested() ? StatusC::STATE_STOPPED : StatusC::STATE_FAILED, 0, 0, 0, 0,
             {}, why);
      std::fprintf(stderr, "pronk-learner: %s\n", why.c_str());
      return rt::shutdownRequested() ? 0 : 1;
    }
    const Plan plan = *plan_opt;
    FilcConfig cfg = loadFilcConfig(a_.config);
    const FilcProblem problem(plan, cfg);  // throws std::invalid_argument if nodes do not fit
    // Plant config (joint gains, fall limits, mass): --sim-config, else the learner config's
    // sim_config (relative to the source tree), else sim/config/default.yaml, as pronk-learn.
    std::string sim_path = a_.sim_config;
    if (sim_path.empty()) {
      const std::string rel = cfg.sim_config.empty() ? "sim/config/default.yaml" : cfg.sim_config;
      sim_path = rel.front() == '/' ? rel : pronk::dataPath(rel);
    }
    sim::SimConfig sim_cfg = sim::loadSimConfig(sim_path);
    sim_cfg.outputs.point = cfg.output_point == "com" ? sim::OutputConfig::Point::kCenterOfMass
                                                      : sim::OutputConfig::Point::kTrunkOrigin;
    node_.logger().info("plant config " + sim_path + ", outputs at the " +
                        (cfg.output_point == "com" ? "whole-body CoM" : "trunk origin") +
                        " (the plant must report this point)");
    if (a_.continuous) return runContinuousMode(plan, cfg, problem, sim_cfg);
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
      while (n_live < wanted.size() && Clock::now() < deadline && !rt::shutdownRequested()) {
        for (std::size_t w = 0; w < wanted.size(); ++w) {
          if (!live[w] && clients[w]->waitForService(0ns)) {
            live[w] = true;
            ++n_live;
          }
        }
        if (n_live < wanted.size()) rt::waitForShutdown(50ms);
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
      return rt::shutdownRequested() ? 0 : 1;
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
      const bool intr = rt::shutdownRequested();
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

    std::ofstream csv(a_.out + "/learning.csv");
    csv << "iteration,mae,cot,wall_s,weighted_mae,clamped,plant_status\n";
    csv.precision(10);
    double best = std::numeric_limits<double>::infinity();
    EpisodicOptions opt;
    opt.iterations = a_.iterations;
    opt.record_final_trajectory = false;
    const pronk::Progress progress(a_.iterations);
    opt.on_phase = [&](const std::string& name) { metered.setPhase(name); };
    opt.on_iteration = [&](const IterationRecord& r) {
      csv << r.iteration << ',' << r.mae << ',' << r.cot << ',' << r.wall_s << ',' << r.weighted_mae
          << ',' << r.clamped << ',' << r.plant_status << '\n';
      csv.flush();
      const FeedforwardProfile prof = plant.lastProfile();
      const PlantResult res = plant.lastResult();
      if (r.plant_ok && std::isfinite(r.mae)) best = std::min(best, r.mae);
      publishFeedforward(prof, static_cast<std::uint64_t>(r.iteration));
      pronk_msgs::msg::StrideResult sr;
      sr.stamp(rt::now());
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
        std::snprintf(buf, sizeof buf, "iteration %d: mae %.4e cot %.3f wall %.2f s %s",
                      r.iteration, r.mae, r.cot, r.wall_s, progress.tag(r.iteration + 1).c_str());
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
    const bool interrupted = rt::shutdownRequested();

    writeWeights(a_.out + "/weights.json", problem, out.final_weights,
                 "pronk-learner episodic (DDS), plan case '" + plan.case_name + "', status " +
                     (interrupted ? std::string("interrupted") : toString(out.status)));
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
    nlohmann::json s;
    s["mode"] = "episodic";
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
    s["plan_case"] = plan.case_name;
    s["iterations_run"] = out.history.size();
    s["status"] = interrupted ? std::string("interrupted") : toString(out.status);
    s["iteration0_mae"] = out.history.front().mae;
    s["last_iteration_mae"] = last.mae;
    s["best_mae"] = out.best_mae;
    s["open_loop_mae"] = ol_mae;
    s["open_loop_cot"] = ol.cot;
    s["add_nominal"] = cfg.add_nominal;
    s["spectral_radius"] = conv.spectral_radius;
    s["h_condition"] = conv.h_condition;
    s["h_identification_wall_s"] = t_ident;
    s["total_wall_s"] = wall;
    s["episode_calls"] = plant.calls();
    s["requests_in_flight_per_worker"] = a_.in_flight;
    {
      const auto [call_s, worker_s] = plant.callAndWorkerSeconds();
      s["episode_call_s"] = call_s;      // learner side, summed over answered calls
      s["worker_episode_s"] = worker_s;  // the workers' handler time, summed
    }
    s["total_cpu_s"] = cpu;  // this process only; the workers' CPU is theirs
    s["reused_episodes"] = out.reused_episodes;
    {
      nlohmann::json ph = nlohmann::json::array();
      for (const PhaseStats& p : metered.phases())
        ph.push_back({{"phase", p.name},
                      {"calls", p.calls},
                      {"episodes", p.episodes},
                      {"wall_s", p.wall_s},
                      {"cpu_s", p.cpu_s},
                      {"episodes_per_s", p.episodesPerSecond()}});
      s["phases"] = ph;
    }
    std::ofstream(a_.out + "/summary.json") << s.dump(1) << '\n';

    std::vector<double> wv(out.final_weights.data(),
                           out.final_weights.data() + out.final_weights.size());
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "%s after %zu iterations: last mae %.4e, best mae %.4e, %.2f s (%ld calls)",
                  interrupted ? "interrupted" : toString(out.status).c_str(), out.history.size(),
                  last.mae, out.best_mae, wall, plant.calls());
    const std::uint8_t st = finalState(out.status, interrupted);
    status(st, static_cast<std::uint32_t>(last.iteration), last.mae, out.best_mae, last.cot, wv,
           buf);
    std::printf("%s\n", buf);
    std::printf("%s", formatPhaseTable(metered.phases(), wall, cpu).c_str());
    // Give reliable readers a moment to receive the final samples.
    status_pub_->waitForSubscriptions(1, 100ms);
    std::this_thread::sleep_for(300ms);
    if (interrupted) return 0;
    return out.status == LearnStatus::kCompleted ? 0 : 1;
  }

 private:
  static void atomicWeights(const std::string& path, const FilcProblem& p,
                            const Eigen::VectorXd& alpha, const std::string& note) {
    saveWeights(weightsFileFor(p, alpha, "continuous", note), path);  // atomic
  }

  /// Continuous learning through the streaming topics (DdsContinuousPlant + runContinuous).
  int runContinuousMode(const Plan& plan, const FilcConfig& cfg, const FilcProblem& problem,
                        const sim::SimConfig& sim_cfg) {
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

    learner::DdsContinuousOptions po;
    po.settle_s = a_.settle_s;
    po.stand_timeout_s = a_.stand_timeout_s;
    po.stream_timeout_s = a_.stream_timeout_s;
    po.command_rate_hz = a_.command_rate_hz;
    po.hold_kp = sim_cfg.kp_default;
    po.hold_kd = sim_cfg.kd_default;
    po.hold_q_ref = sim_cfg.joints.spring_rest_rad;
    po.gravity_mps2 = sim_cfg.gravity_mps2;
    po.fall_min_trunk_height_m = sim_cfg.fall.min_trunk_height_m;
    po.fall_max_abs_pitch_rad = sim_cfg.fall.max_abs_pitch_rad;
    po.fall_max_abs_roll_rad = sim_cfg.fall.max_abs_roll_rad;
    po.mass_kg = sim::Simulator(sim_cfg).totalMass();
    learner::DdsContinuousPlant plant(node_, po);
    {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "continuous: H from %s; rho(I - L W H) = %.9f, learned subspace %.9f "
                    "(%d unlearned directions); waiting for a standing robot",
                    a_.h_in.c_str(), conv.spectral_radius, conv.learned_radius,
                    conv.unlearned_directions);
      status(StatusC::STATE_IDLE, 0, 0, 0, 0, {}, buf);
    }

    std::ofstream csv(a_.out + "/strides.csv");
    csv << "iteration,mae,weighted_mae,distance_m,stride_time_s,cot,wall_s,z_end_m,xd_end_mps,"
           "plant_status,ended_at_apex,t_start_s,t_touchdown_s,t_takeoff_s,max_gap_s\n";
    csv.precision(10);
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
            atomicWeights(
                a_.out + "/weights.json", problem,
                Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size())),
                note + ", running (weights of the last stride)");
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
      const learner::StrideInfo& si = plant.lastStride();
      if (si.ended_at_apex) ++apex_strides;
      csv << r.iteration << ',' << r.mae << ',' << r.weighted_mae << ',' << r.distance_m << ','
          << r.stride_time_s << ',' << r.cot << ',' << r.wall_s << ',' << r.end_state[1] << ','
          << r.end_state[3] << ',' << r.plant_status << ',' << (si.ended_at_apex ? 1 : 0) << ','
          << si.t_start_s << ',' << si.t_touchdown_s << ',' << si.t_takeoff_s << ',' << si.max_gap_s
          << '\n';
      csv.flush();
      if (r.plant_ok && std::isfinite(r.mae)) best = std::min(best, r.mae);
      pronk_msgs::msg::StrideResult sr;
      sr.stamp(rt::now());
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
    const bool interrupted = plant.interrupted() || rt::shutdownRequested();
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!failure.empty()) {
      status(interrupted ? StatusC::STATE_STOPPED : StatusC::STATE_FAILED, 0, 0, 0, 0, {}, failure);
      std::fprintf(stderr, "pronk-learner: %s\n", failure.c_str());
      if (opt.initial_weights)
        atomicWeights(a_.out + "/weights.json", problem, *opt.initial_weights,
                      note + ", unchanged");
      status_pub_->waitForSubscriptions(1, 100ms);
      std::this_thread::sleep_for(300ms);
      return interrupted ? 0 : 1;
    }
    // On a stop (fall, divergence, NaN, interrupt) the library reverts to the best weights.
    const std::string st_name = interrupted ? std::string("interrupted") : toString(out.status);
    atomicWeights(a_.out + "/weights.json", problem, out.final_weights,
                  note + ", status " + st_name);
    atomicWeights(a_.out + "/weights_best.json", problem, out.best_weights, note + ", best");
    {
      std::ofstream f(a_.out + "/com_path.csv");
      f << "t_s,x_m,z_m,pitch_rad,xd_mps,zd_mps,pitch_rate_radps,terrain_z_m\n";
      f.precision(10);
      for (std::size_t i = 0; i < out.t_s.size(); ++i) {
        f << out.t_s[i];
        for (double v : out.x[i]) f << ',' << v;
        f << ",0\n";  // terrain unknown to the learner (flat assumed)
      }
    }
    const IterationRecord* last_ok = nullptr;
    for (const auto& r : out.history)
      if (r.plant_ok) last_ok = &r;
    const int falls = plant.falls();
    nlohmann::json s;
    s["mode"] = "continuous";
    s["transport"] = "dds";
    s["plan_case"] = plan.case_name;
    s["h_in"] = a_.h_in;
    s["weights_in"] = a_.weights_in;
    s["strides"] = out.history.size();
    s["strides_ended_at_apex"] = apex_strides;
    s["distance_m"] = out.distance_m;
    s["falls"] = falls;
    s["status"] = st_name;
    s["final_mae"] = last_ok ? last_ok->mae : std::nan("");
    s["final_weighted_mae"] = last_ok ? last_ok->weighted_mae : std::nan("");
    s["first_mae"] = out.history.empty() ? std::nan("") : out.history.front().mae;
    s["best_mae"] = std::isfinite(best) ? best : std::nan("");
    s["spectral_radius"] = out.convergence.spectral_radius;
    s["learned_subspace_radius"] = out.convergence.learned_radius;
    s["unlearned_directions"] = out.convergence.unlearned_directions;
    s["clamped_total"] = out.clamp_count;
    s["plant_time_s"] = out.t_s.empty() ? 0.0 : out.t_s.back() - out.t_s.front();
    s["wall_s"] = wall;
    std::ofstream(a_.out + "/summary.json") << s.dump(1) << '\n';
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "continuous (DDS): %s after %zu strides, distance %.3f m, falls %d, final mae "
                  "%.4e, %.1f s",
                  st_name.c_str(), out.history.size(), out.distance_m, falls,
                  last_ok ? last_ok->mae : std::nan(""), wall);
    const std::uint8_t st = finalState(out.status, interrupted);
    std::vector<double> wv(out.final_weights.data(),
                           out.final_weights.data() + out.final_weights.size());
    status(st, static_cast<std::uint32_t>(out.history.empty() ? 0 : out.history.back().iteration),
           last_ok ? last_ok->mae : 0.0, std::isfinite(best) ? best : 0.0,
           last_ok ? last_ok->cot : 0.0, wv, buf);
    std::printf("%s\n", buf);
    status_pub_->waitForSubscriptions(1, 100ms);
    std::this_thread::sleep_for(300ms);
    if (interrupted) return 0;
    return (falls == 0 && out.status == LearnStatus::kCompleted) ? 0 : 1;
  }

  Args a_;
  rt::Node node_;
  std::shared_ptr<rt::Publisher<pronk_msgs::msg::LearningStatus>> status_pub_;
  std::shared_ptr<rt::Publisher<pronk_msgs::msg::FeedforwardProfile>> ff_pub_;
  std::shared_ptr<rt::Publisher<pronk_msgs::msg::StrideResult>> stride_pub_;
};

}  // namespace

int main(int argc, char** argv) {
  if (!pronk::rt::initCommandLine(argc, argv, "pronk-learner")) return 2;  // --ros-args
  Args a;
  try {
    a = parseArgs(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "pronk-learner: %s\n%s", e.what(), kUsage);
    return 2;
  }
  rt::installSignalHandlers();
  try {
    Learner learner(a);
    return learner.run();
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "pronk-learner: config: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "pronk-learner: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk-learner: error: %s\n", e.what());
    return 1;
  }
}
