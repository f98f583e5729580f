#include "dds_episodic_plant.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "pronk/services/convert.hpp"

namespace pronk::learner {
namespace {

using namespace std::chrono_literals;
using learner::EpisodeSpec;
using learner::PlantResult;
using EpisodeReq = pronk_msgs::srv::Episode_Request;
using EpisodeRes = pronk_msgs::srv::Episode_Response;
namespace ResC = pronk_msgs::srv::Episode_Response_Constants;

}  // namespace

std::vector<std::string> DdsEpisodicPlant::liveWorkers() const {
  std::vector<std::string> out;
  for (std::size_t w = 0; w < clients_.size(); ++w)
    if (live_[w]) out.push_back(service_names_[w]);
  return out;
}

DdsEpisodicPlant::DdsEpisodicPlant(services::Node& node,
                                   std::vector<std::shared_ptr<EpisodeClient>> clients,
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
  for (std::size_t slot = 0; slot < in_flight_ * clients_.size(); ++slot)
    callers_.emplace_back([this, slot] { caller(slot); });
}

DdsEpisodicPlant::~DdsEpisodicPlant() {
  {
    std::lock_guard<std::mutex> lock(qmu_);
    pool_stop_ = true;
  }
  qcv_.notify_all();
  for (auto& t : callers_) t.join();
  {
    std::lock_guard<std::mutex> lock(state_mu_);
    stop_ = true;
  }
  state_cv_.notify_all();
  monitor_.join();
}

PlantResult DdsEpisodicPlant::run(const EpisodeSpec& spec) {
  // A single episode (an iteration) is called from this thread on the first live worker: no
  // pool wake-ups on its round trip. Only when that worker is lost mid-call does the episode go
  // through the pool, which waits for a live worker.
  std::optional<PlantResult> direct;
  {
    std::lock_guard<std::mutex> one_batch(dispatch_mu_);
    for (std::size_t w = 0; w < clients_.size() && !direct; ++w) {
      if (!live_[w]) continue;
      bool lost = false;
      double handler_s = -1.0;
      PlantResult r = callOn(w, spec, &lost, &handler_s);
      if (lost) {
        ++redispatched_;
        break;
      }
      direct = std::move(r);
    }
  }
  PlantResult r = direct ? std::move(*direct) : std::move(dispatch({spec}).front());
  std::lock_guard<std::mutex> lock(last_mu_);
  last_profile_ = spec.profile;
  last_result_ = r;
  return r;
}

std::vector<PlantResult> DdsEpisodicPlant::runBatch(const std::vector<EpisodeSpec>& specs) {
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

std::vector<std::set<std::string>> DdsEpisodicPlant::inGraph() const {
  std::vector<std::set<std::string>> present(clients_.size());
  for (const services::EndpointInfo& e : node_.context().graph().endpoints()) {
    if (!e.is_writer || services::ddsTopicKind(e.dds_topic) != 'r') continue;
    if (e.dds_type.find("Episode_Response") == std::string::npos) continue;
    for (std::size_t w = 0; w < clients_.size(); ++w)
      if (e.ros_name == service_names_[w]) present[w].insert(e.guid);
  }
  return present;
}

void DdsEpisodicPlant::event(std::size_t w, const std::string& what) {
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

void DdsEpisodicPlant::monitor() {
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

struct DdsEpisodicPlant::Batch {
  const std::vector<EpisodeSpec>* specs = nullptr;
  std::vector<PlantResult> out;
  std::vector<std::size_t> queue;  // episode indices not yet answered, taken from the back
  std::size_t done = 0;
  Clock::time_point no_worker_since;
  bool give_up = false;
  std::size_t per_worker = 1;  // callers of each worker that take part
  int inside = 0;              // callers working on this batch
  // Per worker: first request sent, last reply taken, handler time summed.
  std::vector<Clock::time_point> first_send, last_reply;
  std::vector<double> busy;
  std::vector<int> answered;
  bool finished() const { return done == specs->size() || give_up; }
};

void DdsEpisodicPlant::caller(std::size_t slot) {
  const std::size_t w = slot % clients_.size(), rank = slot / clients_.size();
  std::uint64_t seen = 0;
  std::unique_lock<std::mutex> lock(qmu_);
  for (;;) {
    qcv_.wait(lock, [&] { return pool_stop_ || (batch_ != nullptr && generation_ != seen); });
    if (pool_stop_) return;
    seen = generation_;
    Batch& b = *batch_;
    if (rank >= b.per_worker) continue;
    ++b.inside;
    work(b, w, lock);
    if (--b.inside == 0 && b.finished()) done_cv_.notify_one();
  }
}

void DdsEpisodicPlant::work(Batch& b, std::size_t w, std::unique_lock<std::mutex>& lock) {
  for (;;) {
    for (;;) {
      if (b.finished()) return;
      if (services::shutdownRequested()) {
        b.give_up = true;
        qcv_.notify_all();
        return;
      }
      bool any_live = false;
      for (std::size_t k = 0; k < clients_.size(); ++k) any_live = any_live || live_[k];
      if (any_live) {
        b.no_worker_since = Clock::now();
      } else if (Clock::now() - b.no_worker_since > no_worker_wait_) {
        b.give_up = true;  // no live worker for --wait-s: fail the remaining episodes
        qcv_.notify_all();
        return;
      }
      if (live_[w] && !b.queue.empty()) break;
      qcv_.wait_for(lock, 50ms);
    }
    const std::size_t i = b.queue.back();
    b.queue.pop_back();
    lock.unlock();
    bool lost = false;
    double handler_s = -1.0;
    const auto t_send = Clock::now();
    PlantResult r = callOn(w, (*b.specs)[i], &lost, &handler_s);
    const auto t_reply = Clock::now();
    lock.lock();
    if (handler_s >= 0.0) {
      b.first_send[w] = std::min(b.first_send[w], t_send);
      b.last_reply[w] = std::max(b.last_reply[w], t_reply);
      b.busy[w] += handler_s;
      ++b.answered[w];
    }
    if (lost) {
      b.queue.push_back(i);  // re-dispatch to a live worker
      ++redispatched_;
      qcv_.notify_all();  // callers waiting for an episode
    } else {
      b.out[i] = std::move(r);
      ++b.done;
      if (b.finished()) qcv_.notify_all();  // callers waiting with nothing left: leave now
    }
  }
}

std::vector<PlantResult> DdsEpisodicPlant::dispatch(const std::vector<EpisodeSpec>& specs) {
  std::lock_guard<std::mutex> one_batch(dispatch_mu_);
  const std::size_t n = clients_.size();
  Batch b;
  b.specs = &specs;
  b.out.resize(specs.size());
  for (std::size_t i = specs.size(); i-- > 0;) b.queue.push_back(i);
  b.no_worker_since = Clock::now();
  // in_flight_ callers per worker: the next request is already queued at the worker while it
  // simulates, so it never idles during a reply's round trip (the worker runs them in turn).
  // Fewer when the batch is small (a single iteration: one caller per worker, whichever worker
  // is free and live takes it).
  b.per_worker = std::max<std::size_t>(1, std::min(in_flight_, (specs.size() + n - 1) / n));
  b.first_send.assign(n, Clock::time_point::max());
  b.last_reply.assign(n, Clock::time_point::min());
  b.busy.assign(n, 0.0);
  b.answered.assign(n, 0);
  const auto t_start = Clock::now();
  {
    // The pool's callers (started once: no thread creation per episode) take the batch.
    std::unique_lock<std::mutex> lock(qmu_);
    batch_ = &b;
    ++generation_;
    qcv_.notify_all();
    done_cv_.wait(lock, [&] { return b.finished() && b.inside == 0; });
    batch_ = nullptr;  // a caller that wakes late finds no batch
  }
  if (specs.size() > 1) {
    const auto sec = [&](Clock::time_point t) {
      return std::chrono::duration<double>(t - t_start).count();
    };
    std::lock_guard<std::mutex> lock(timing_mu_);
    last_batch_.wall_s = sec(Clock::now());
    last_batch_.first_send_s.assign(n, 0.0);
    last_batch_.last_reply_s.assign(n, 0.0);
    last_batch_.busy_s = b.busy;
    last_batch_.episodes = b.answered;
    for (std::size_t w = 0; w < n; ++w) {
      if (b.answered[w] == 0) continue;
      last_batch_.first_send_s[w] = sec(b.first_send[w]);
      last_batch_.last_reply_s[w] = sec(b.last_reply[w]);
    }
    for (std::size_t w = 0; w < n; ++w) {
      if (b.busy[w] <= 0.0) continue;
      batch_busy_s_ += b.busy[w];
      batch_span_s_ += std::chrono::duration<double>(b.last_reply[w] - b.first_send[w]).count();
    }
  }
  if (b.done < specs.size()) {
    const std::string why = services::shutdownRequested()
                                ? "interrupted"
                                : "no live episode worker (all lost or timed out)";
    for (std::size_t i : b.queue) b.out[i] = failed(why);
  }
  return std::move(b.out);
}

PlantResult DdsEpisodicPlant::failed(const std::string& why) {
  PlantResult r;
  r.ok = false;
  r.status = why;
  return r;
}

PlantResult DdsEpisodicPlant::callOn(std::size_t w, const EpisodeSpec& spec, bool* lost,
                                     double* handler_s) {
  *lost = false;
  if (services::shutdownRequested()) return failed("interrupted");
  EpisodeReq req;
  req.episode_id(next_id_++);
  for (int k = 0; k < kNumSagittalStates; ++k) req.initial_state()[k] = spec.x0[k];
  req.feedforward(services::toMsg(spec.profile));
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
      clients_[w]->call(req, timeout_, [&] { return !live_[w] || services::shutdownRequested(); });
  if (res) {
    std::lock_guard<std::mutex> lock(timing_mu_);
    call_s_ += std::chrono::duration<double>(Clock::now() - t_call).count();
    worker_s_ += res->wall_s();
    *handler_s = res->wall_s();
  }
  if (!res) {
    if (services::shutdownRequested()) return failed("interrupted");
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
      ok ? "ok" : (res->status() == ResC::STATUS_FELL ? "fell: " : "sim_failure: ") + res->reason();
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
  for (std::size_t i = 0; i < res->output_times_s().size() && i < spec.output_times_s.size(); ++i) {
    if (res->output_times_s()[i] != spec.output_times_s[i]) {
      r.ok = false;
      r.status = "output time mismatch from " + names(w);
    }
  }
  r.energy_J = res->energy_j();
  r.cot = res->cot();
  r.distance_m = res->distance_m();
  const auto& an = res->energy_audit_names();
  const auto& av = res->energy_audit_values();
  for (std::size_t i = 0; i < an.size() && an.size() == av.size(); ++i)
    r.energy_audit.emplace_back(an[i], av[i]);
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

std::string DdsEpisodicPlant::names(std::size_t w) const {
  return "worker " + std::to_string(w) + " (" + service_names_[w] + ")";
}

}  // namespace pronk::learner
